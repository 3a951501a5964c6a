"""What a user runs: the command line, the browser explorer, the paper's reproduction and
the shipped example files.
Imports anything; nothing imports it.
"""
