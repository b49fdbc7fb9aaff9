"""prtgrade — the prtlab autograder.

Student code only ever runs as a subprocess of the grader (sandbox.py); the grader imports
nothing from a submission. Gradescope's results.json is written by results.py, always.
"""

__version__ = "0.1.0"
