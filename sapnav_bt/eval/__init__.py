"""Evaluation: metrics, the episode runner, scripted agents, benchmark suites, dataset loaders,
executors and reports.
"""
