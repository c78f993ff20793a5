"""The shape of the SPH core's source (issue #7, must-show 3): no hand-written function takes more
than 12 parameters. Particle sets travel as named views and generated passes bind their
arguments by name (sph_core.assembly); the generated sources live under __pycache__ and are
not hand-written."""
import ast
from pathlib import Path

import sph_core

LIMIT = 12


def test_no_hand_written_function_takes_more_than_twelve_parameters():
    root = Path(sph_core.__file__).parent
    wide = []
    files = [p for p in root.rglob("*.py") if "__pycache__" not in p.parts]
    assert len(files) > 15
    for path in files:
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                a = node.args
                count = len(a.posonlyargs) + len(a.args) + len(a.kwonlyargs) + bool(a.vararg) + bool(a.kwarg)
                if count > LIMIT:
                    wide.append(f"{path.relative_to(root)}:{node.lineno} {node.name} ({count})")
    assert not wide, wide
