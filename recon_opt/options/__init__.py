"""What a user asks for, made into what the library runs: command-line options into seabeds,
mission configurations and solve settings, and a mission log into the mission it flew.

Both the command line and the studies go through here, so an option means one thing wherever
it is given.
"""
