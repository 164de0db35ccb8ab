"""movesim: the Python side of the human movement FMUs (controls, forward runs, costs and optimisation).

Importable without sys.path changes once scripts/setup_venv.sh has written movesim.pth into the venv.
"""
