"""Many runs: `acdc sweep` crosses a base scenario with axes (scenes,
prompts, seeds, disturbance draws, any field by dotted path) and runs every
point as a full `acdc run` on Ray, locally or on a cluster.

`config.py` reads the sweep file and expands it into validated points (pure);
`results.py` holds the manifest of finished points and writes the results
tables and figure (pure); `runner.py` runs one point (in a Ray worker) and
drives the sweep; `cli.py` is the command line.
"""
