"""Plain descriptions of the code to generate: arguments, outputs, functions, models.

A :class:`ModelSpec` says everything the templates need: the input arrays (in order), the
functions and their output matrices, optional transfer functions. It holds SymPy objects but
no generated text; :func:`derive.codegen.render` turns it into files.
"""

from __future__ import annotations

import keyword
import re
from dataclasses import dataclass, field

import sympy

__all__ = ["Argument", "Output", "Function", "ModelSpec", "SpecError"]

_IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_TEMP = re.compile(r"^t[0-9]+$")
# Names the generated Python or C code uses itself (or C keywords): outputs and arguments
# may not take them.
_RESERVED = frozenset(
    {"np", "batch", "n", "i", "out", "size_t", "double", "const", "int", "void", "return",
     "float", "char", "long", "short", "unsigned", "signed", "static", "struct", "if", "else",
     "for", "while", "do", "switch", "case", "default", "break", "continue", "goto", "sizeof",
     "typedef", "union", "enum", "extern", "register", "volatile", "auto", "inline",
     "restrict", "bool", "main", "abs", "min", "max"}
)


class SpecError(ValueError):
    """A model specification cannot be turned into code (bad name, size or symbol)."""


def _check_identifier(kind: str, value: str) -> None:
    if not isinstance(value, str) or not _IDENT.match(value):
        raise SpecError(
            f"{kind} name {value!r} is not an identifier; expected letters, digits and "
            "underscores not starting with a digit; rename it"
        )
    if keyword.iskeyword(value) or value in _RESERVED or _TEMP.match(value):
        raise SpecError(
            f"{kind} name {value!r} is reserved in the generated code (Python or C keyword, "
            "a name the templates use, or a temporary t<N>); rename it"
        )


@dataclass(frozen=True)
class Argument:
    """One input array of the generated functions.

    Parameters
    ----------
    name : str
        Array name in the generated code, ``"x"``, ``"u"`` or ``"p"`` (any identifier works).
    symbols : tuple of sympy.Symbol
        The symbols in slot order: ``symbols[k]`` is read from ``name[k]``.
    names : tuple of str
        Public names of the slots (``"u"``, ``"alpha"``, ``"CL_alpha"``), same order.
    units : tuple of str
        Units of the slots for the docstrings and headers, same order.
    doc : str
        One line describing the argument.

    Examples
    --------
    >>> import sympy
    >>> g, l = sympy.symbols("g l")
    >>> Argument("p", (g, l), ("g", "l"), ("m/s^2", "m"), "parameters").size
    2
    """

    name: str
    symbols: tuple
    names: tuple
    units: tuple
    doc: str = ""

    def __post_init__(self):
        _check_identifier("argument", self.name)
        object.__setattr__(self, "symbols", tuple(self.symbols))
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "units", tuple(self.units))
        n = len(self.symbols)
        for what, seq in (("names", self.names), ("units", self.units)):
            if len(seq) != n:
                raise SpecError(
                    f"argument {self.name!r}: {what} has {len(seq)} entries but symbols has "
                    f"{n}; give one entry per symbol"
                )
        for s in self.symbols:
            if not isinstance(s, sympy.Symbol):
                raise SpecError(
                    f"argument {self.name!r}: slot {s!r} is a {type(s).__name__}, expected a "
                    "sympy Symbol; pass the symbols themselves"
                )
        if len(set(self.symbols)) != n:
            raise SpecError(f"argument {self.name!r}: a symbol appears twice in symbols")
        if n == 0:
            raise SpecError(f"argument {self.name!r} has no symbols; drop it or add symbols")

    @property
    def size(self) -> int:
        """Number of slots."""
        return len(self.symbols)


@dataclass(frozen=True)
class Output:
    """One output matrix of a generated function.

    An output is returned as a vector (NumPy shape ``(rows,)``, batched ``(N, rows)``) when
    ``vector`` is true, else as a matrix (``(rows, cols)``, batched ``(N, rows, cols)``).
    ``vector=None`` (default) follows the notation: a one-column matrix whose name starts
    with a lowercase letter (``f``, ``dfdt``, ``num``) is a vector, one named with an
    uppercase letter (``B`` of a one-input model) stays a matrix. C stores it row-major.

    Examples
    --------
    >>> import sympy
    >>> Output("f", sympy.Matrix([1, 2])).shape
    (2,)
    >>> Output("B", sympy.Matrix([1, 2])).shape
    (2, 1)

    ``names`` gives every entry (row-major) a public name; the generated modules list them
    (``SIGNATURES[function]["names"]``, C slot macros ``<MODEL>_<FUNCTION>_<OUTPUT>_<name>``),
    so many scalar results can be one output array, one memory stream in a batch:

    >>> Output("d", sympy.Matrix([1, 2]), names=("X_u", "M_q")).names
    ('X_u', 'M_q')
    """

    name: str
    expr: sympy.Matrix
    doc: str = ""
    vector: bool | None = None
    names: tuple = ()

    def __post_init__(self):
        _check_identifier("output", self.name)
        if not isinstance(self.expr, sympy.MatrixBase):
            raise SpecError(
                f"output {self.name!r}: expr is a {type(self.expr).__name__}, expected a "
                "sympy Matrix; wrap it as sympy.Matrix(...)"
            )
        object.__setattr__(self, "expr", sympy.ImmutableMatrix(self.expr))
        cols = self.expr.shape[1]
        if self.vector is None:
            object.__setattr__(self, "vector", cols == 1 and not self.name[0].isupper())
        elif self.vector and cols != 1:
            raise SpecError(
                f"output {self.name!r}: vector=True needs a one-column matrix, found shape "
                f"{self.expr.shape}; pass vector=False or a column"
            )
        names = tuple(self.names)
        object.__setattr__(self, "names", names)
        if names:
            size = self.expr.shape[0] * cols
            if len(names) != size:
                raise SpecError(
                    f"output {self.name!r}: {len(names)} entry names for {size} entries "
                    f"(shape {self.expr.shape}); give one name per entry, row-major, or none"
                )
            for n in names:
                _check_identifier(f"output {self.name!r} entry", n)
            dup = sorted({n for n in names if names.count(n) > 1})
            if dup:
                raise SpecError(f"output {self.name!r}: entry names {dup} repeat; make them "
                                "unique")

    @property
    def shape(self) -> tuple:
        """NumPy shape of one result (without the batch dimension)."""
        r, c = self.expr.shape
        return (r,) if self.vector else (r, c)

    @property
    def size(self) -> int:
        """Number of entries."""
        r, c = self.expr.shape
        return r * c


@dataclass(frozen=True)
class Function:
    """One generated function: arguments in, output matrices out.

    Parameters
    ----------
    name : str
        Function name (``state_matrices``); the C name is ``<model>_<name>``.
    args : tuple of str
        Names of the arguments it takes, in call order, e.g. ``("x", "u", "p")``.
    outputs : tuple of Output
        Its results, in return order.
    doc : str
        Docstring text.
    replacements : tuple of (Symbol, Expr)
        Optional precomputed straight-line program (see :func:`jacobian_outputs`): the
        output expressions may then use these temporaries, each defined in terms of the
        arguments and earlier temporaries. Common subexpressions are still eliminated
        over the whole program.
    """

    name: str
    args: tuple
    outputs: tuple
    doc: str = ""
    replacements: tuple = field(default=())

    def __post_init__(self):
        _check_identifier("function", self.name)
        object.__setattr__(self, "args", tuple(self.args))
        object.__setattr__(self, "outputs", tuple(self.outputs))
        object.__setattr__(self, "replacements", tuple(tuple(r) for r in self.replacements))
        if not self.outputs:
            raise SpecError(f"function {self.name!r} has no outputs; add at least one Output")
        names = [o.name for o in self.outputs]
        if len(set(names)) != len(names) or set(names) & set(self.args):
            raise SpecError(
                f"function {self.name!r}: output names {names} must be distinct and differ "
                f"from the argument names {list(self.args)}"
            )


@dataclass(frozen=True)
class ModelSpec:
    """A model to generate: ``generated/<name>.py`` and ``generated/c/<name>.{h,c}``.

    Parameters
    ----------
    name : str
        Model name, used for the file names and as the C prefix.
    doc : str
        Module docstring (first line is the summary).
    arguments : tuple of Argument
        All input arrays any function uses.
    functions : tuple of Function
        The generated functions.
    transfer_functions : tuple of (str, Output, Output)
        Optional ``(key, numerator, denominator)``: coefficient vectors (one-column
        matrices, highest power first) in the parameters ``p``. The NumPy module then gains
        ``transfer_function_coefficients(p)`` returning ``{key: (num, den)}``.
    states, inputs : tuple of str
        State and input names documented as ``STATES`` and ``INPUTS`` when the model has
        no ``x`` or ``u`` argument (a linear model whose functions take only ``p``).
    constants : tuple of (str, value, str)
        Module constants ``(NAME, value, doc)``: upper-case names, values ``str``, ``int``,
        ``float`` or ``bool``; written to the NumPy module (and its ``__all__``), the
        compiled module and, as a comment, the C header. The checked-in models declare
        ``INERTIA_AXES`` this way, which :func:`derive.analysis.parameter_vector` reads.
    """

    name: str
    doc: str
    arguments: tuple
    functions: tuple
    transfer_functions: tuple = ()
    states: tuple = ()
    inputs: tuple = ()
    constants: tuple = ()

    def __post_init__(self):
        _check_identifier("model", self.name)
        for attr in ("arguments", "functions", "transfer_functions", "states", "inputs",
                     "constants"):
            object.__setattr__(self, attr, tuple(getattr(self, attr)))
        self._check_constants()
        arg_names = [a.name for a in self.arguments]
        if len(set(arg_names)) != len(arg_names):
            raise SpecError(f"model {self.name!r}: argument names {arg_names} repeat")
        seen = {}
        for a in self.arguments:
            for s in a.symbols:
                if s in seen:
                    raise SpecError(
                        f"model {self.name!r}: symbol {s} is in argument {seen[s]!r} and "
                        f"{a.name!r}; a symbol may have one slot only"
                    )
                seen[s] = a.name
        fn_names = [f.name for f in self.functions]
        if len(set(fn_names)) != len(fn_names):
            raise SpecError(f"model {self.name!r}: function names {fn_names} repeat")
        if self.transfer_functions and "transfer_function_coefficients" in fn_names:
            raise SpecError(
                f"model {self.name!r}: a function is named transfer_function_coefficients, "
                "which the transfer functions generate; rename it"
            )
        for f in self.functions:
            for a in f.args:
                if a not in arg_names:
                    raise SpecError(
                        f"function {f.name!r} takes argument {a!r}, which model "
                        f"{self.name!r} does not define; expected one of {arg_names}"
                    )
        for tf in self.transfer_functions:
            if len(tf) != 3 or not isinstance(tf[0], str):
                raise SpecError(
                    f"model {self.name!r}: transfer function entry {tf!r} is not "
                    "(key, numerator Output, denominator Output)"
                )
            for o in tf[1:]:
                if not isinstance(o, Output) or o.expr.shape[1] != 1:
                    raise SpecError(
                        f"model {self.name!r}: transfer function {tf[0]!r} coefficients "
                        "must be Outputs with a one-column matrix (highest power first)"
                    )
            if "p" not in arg_names:
                raise SpecError(
                    f"model {self.name!r}: transfer functions are functions of p, but the "
                    "model has no argument 'p'"
                )

    def _check_constants(self):
        seen = set()
        for c in self.constants:
            if not (isinstance(c, tuple) and len(c) == 3 and isinstance(c[0], str)
                    and isinstance(c[2], str)):
                raise SpecError(
                    f"model {self.name!r}: constant {c!r} is not a (NAME, value, doc) tuple")
            name, value, _ = c
            if not re.fullmatch(r"[A-Z][A-Z0-9_]*", name):
                raise SpecError(
                    f"model {self.name!r}: constant name {name!r} must be upper case "
                    "(letters, digits, underscores), e.g. 'INERTIA_AXES'")
            if name in _RESERVED_CONSTANTS or name in seen:
                raise SpecError(
                    f"model {self.name!r}: constant {name!r} repeats or is a name the "
                    f"generated module defines itself ({', '.join(_RESERVED_CONSTANTS)}); "
                    "rename it")
            if not isinstance(value, (str, int, float, bool)):
                raise SpecError(
                    f"model {self.name!r}: constant {name!r} = {value!r} "
                    f"({type(value).__name__}); expected a str, int, float or bool")
            seen.add(name)

    def argument(self, name: str) -> Argument:
        """Return the argument called ``name``."""
        for a in self.arguments:
            if a.name == name:
                return a
        raise KeyError(f"model {self.name!r} has no argument {name!r}")

    @property
    def state_names(self) -> tuple:
        """Names of the states: the ``x`` argument's names, else :attr:`states`."""
        return self.argument("x").names if _has(self, "x") else self.states

    @property
    def input_names(self) -> tuple:
        """Names of the inputs: the ``u`` argument's names, else :attr:`inputs`."""
        return self.argument("u").names if _has(self, "u") else self.inputs

    @property
    def parameter_names(self) -> tuple:
        """Names of the parameters (the ``p`` argument), empty without one."""
        return self.argument("p").names if _has(self, "p") else ()


_RESERVED_CONSTANTS = ("STATES", "INPUTS", "PARAMETERS", "SIGNATURES", "BLOCK", "BACKEND",
                       "EXTENSION")


def _has(spec: ModelSpec, name: str) -> bool:
    return any(a.name == name for a in spec.arguments)
