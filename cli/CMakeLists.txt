# cli: the single `bguard` executable.
