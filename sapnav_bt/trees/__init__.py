"""Tree builders per granularity, the VLFM-style baseline, the paper's ablations, and declarative tree files."""
