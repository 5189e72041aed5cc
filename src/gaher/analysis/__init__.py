"""Raw logs -> tidy tables -> figures, tables and the report's numbers.

The split follows rliable: ``logs`` reads raw files into tidy frames, ``metrics`` holds pure
functions of one curve, ``statistics`` the bootstrap (always with an explicit Generator),
``tables`` and ``plots`` only format what the aggregation wrote, and ``cli`` is what the
Snakemake rules call. docs/analysis.md lists the tables and figures.
"""
