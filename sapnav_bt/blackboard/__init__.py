"""Typed blackboard schema: every key the trees share, its type, and which leaves read and write it."""
