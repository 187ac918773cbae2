"""Agent-side maps built from RGB-D + odometry: obstacle, explored, frontier, height, value and
object maps, the planner and the controller.
"""
