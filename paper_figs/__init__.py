"""Figure scripts: each ``fig_*.py`` has ``make(data) -> Figure`` and reads saved runs only."""
