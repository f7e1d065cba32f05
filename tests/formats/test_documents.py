"""Versioned JSON for seabeds, knowledge and instances."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from recon_opt.formats.documents import (
    instance_from_dict,
    instance_to_dict,
    knowledge_from_dict,
    knowledge_to_dict,
    read_document,
    read_instance,
    read_seabed,
    seabed_from_dict,
    seabed_to_dict,
    write_document,
)
from recon_opt.mission.loop import run_phase1
from recon_opt.models import ReconInputError
from recon_opt.world.seabed import random_seabed


def test_round_trips(tmp_path: Path) -> None:
    """Seabed, knowledge and instance survive a trip through a JSON file."""
    p1 = run_phase1(random_seabed(12, 0.5, 1.5, 2))
    assert seabed_from_dict(json.loads(json.dumps(seabed_to_dict(p1.seabed)))) == p1.seabed
    assert (
        knowledge_from_dict(json.loads(json.dumps(knowledge_to_dict(p1.knowledge)))) == p1.knowledge
    )
    path = write_document(instance_to_dict(p1.instance), tmp_path / "inst.json")
    back = read_instance(path)
    assert back == p1.instance
    assert (back.distances == p1.instance.distances).all()
    write_document(seabed_to_dict(p1.seabed), tmp_path / "sb.json")
    assert read_seabed(tmp_path / "sb.json") == p1.seabed


def test_ascii_map_file(tmp_path: Path) -> None:
    """A text file holding an ASCII map is read as a seabed."""
    (tmp_path / "m.txt").write_text("..#\n#..\n...\n")
    assert read_seabed(tmp_path / "m.txt").to_ascii() == "..#\n#..\n..."


def test_no_overwrite_without_force(tmp_path: Path) -> None:
    """An existing file is never overwritten unless asked."""
    target = tmp_path / "x.json"
    target.write_text("precious")
    with pytest.raises(ReconInputError, match="exists; pass force=True"):
        write_document({"a": 1}, target)
    assert target.read_text() == "precious"
    write_document({"a": 1}, target, force=True)
    assert json.loads(target.read_text()) == {"a": 1}


def _instance_doc() -> dict:  # type: ignore[type-arg]
    return instance_to_dict(run_phase1(random_seabed(8, 0.6, 1.0, 1)).instance)


def _edit(**changes: object) -> dict:  # type: ignore[type-arg]
    doc = _instance_doc()
    for key, value in changes.items():
        if value is KeyError:
            del doc[key]
        else:
            doc[key] = value
    return doc


@pytest.mark.parametrize(
    ("doc", "message"),
    [
        (_edit(version=2), "version 2 of recon_opt.instance is not supported"),
        (_edit(schema="recon_opt.seabed"), "schema must be 'recon_opt.instance'"),
        (_edit(lam=KeyError), "field 'lam' is missing"),
        (_edit(lam="big"), "field 'lam' has the wrong type"),
        (_edit(lam=-1), "lam must be finite and >= 0"),
        (_edit(n=True), "field 'n' has the wrong type"),
        (_edit(budget="x"), "field 'budget' must be a number or null"),
        (_edit(waypoints=[{"id": "w", "row": 0}]), "field 'waypoints\\[0\\].col' is missing"),
        (
            _edit(hypotheses=[{"id": 0, "status": "maybe"}]),
            "'hypotheses\\[0\\].status' is not a status",
        ),
        ([1, 2], "must be a JSON object"),
    ],
)
def test_bad_instance_documents(doc: object, message: str) -> None:
    """Each malformed instance document is refused, naming the field."""
    with pytest.raises(ReconInputError, match=message):
        instance_from_dict(doc)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{not json", "is not valid JSON: .* at line 1, column 2"),
        ("[1, 2]", "must hold a JSON object"),
        ("", "is not valid JSON"),
    ],
)
def test_bad_json_files(tmp_path: Path, text: str, message: str) -> None:
    """Unreadable or invalid JSON files give a clear error with the file name."""
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(ReconInputError, match=message):
        read_document(path)


def test_missing_file(tmp_path: Path) -> None:
    """A missing file is named."""
    with pytest.raises(ReconInputError, match="does not exist"):
        read_document(tmp_path / "nope.json")
    with pytest.raises(ReconInputError, match="does not exist"):
        read_seabed(tmp_path / "nope.txt")


def test_bad_knowledge_and_seabed_documents() -> None:
    """Knowledge and seabed documents with bad rows are refused."""
    with pytest.raises(ReconInputError, match="unknown character 'x'"):
        knowledge_from_dict(
            {"schema": "recon_opt.knowledge", "version": 1, "side_m": 2000, "rows": ["??x"] * 3}
        )
    with pytest.raises(ReconInputError, match="ragged"):
        seabed_from_dict(
            {
                "schema": "recon_opt.seabed",
                "version": 1,
                "side_m": 2000,
                "rows": ["...", ".."],
            }
        )
