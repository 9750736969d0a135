"""Benchmark campaigns: trials in SQLite (:mod:`.campaign`), their tables (:mod:`.tables`)
and OMPL's benchmark log format (:mod:`.ompl_log`).
"""
