"""Gait (chapter section 4): the GaitSkeleton FMU's names, excitation controls, forward runs, the cost (4.0.2)
and its optimisation.

Submodules are imported explicitly (``from movesim.gait.controls import Controls``) so that importing the
package stays cheap and needs neither FMPy nor Dask.
"""
