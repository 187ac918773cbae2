"""py_trees leaves, grouped by concern (perceive, explore, candidate, avv, act); each is a thin
adapter from the blackboard to a service call.
"""
