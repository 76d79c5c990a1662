"""Reports people open without Python: a self-contained HTML page of a run or a study."""
