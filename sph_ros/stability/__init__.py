"""The stiff and extreme suite (`sph-ros stability`): cases.py lists the rows, runner.py runs one,
report.py writes the table, suite.py is the command."""
