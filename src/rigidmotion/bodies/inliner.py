"""Inline the calls of small kernels into a function, from their own source, once per process.

A Python function call costs more than the arithmetic of a kernel such as
:func:`~rigidmotion.bodies.kernels.rotate` (six products). :func:`inline_calls` writes a
function's source again with every call of a given kernel replaced by the kernel's
body, so a hot function keeps calling the kernels in its source (each formula is
written once, in :mod:`~rigidmotion.bodies.kernels`, which numba compiles unchanged)
while the function that runs makes no call to them.

A call is inlined where it is a whole statement: ``target = kernel(...)``,
``return kernel(...)`` or ``kernel(...)``, with one positional argument for each
parameter (no keywords, no ``*args``, no defaults taken); any other call is left as it
is. In the inlined body:

- every local of the kernel (its parameters, and every name it assigns) gets a
  name of its own, ``<kernel>_<n>_<name>``;
- a parameter whose argument is a name or a constant is that name or constant
  (the kernel never assigns it); any other argument is evaluated once, in argument
  order, into the parameter's local before the body, as a call would;
- a global of the kernel's module that is a number (a threshold such as
  ``_SERIES_ANGLE2``) is written as its value (``repr`` of a float reads back to the
  same float); any other (``math``, another kernel) is bound to the function as a
  closure variable ``_inline_<name>``;
- an ``if`` with a ``return`` in a branch gets the statements after it copied into
  each branch (tail duplication), so every ``return`` ends its path; it then becomes
  the assignment of the call's target (or the caller's ``return``).

So the inlined function evaluates the same floating-point operations on the same
operands in the same order as the original: its results are the same to the bit.
Kernels called by a kernel are inlined in turn if they are in the set.

The generated source is registered with :mod:`linecache` (tracebacks show it) and
kept as the function's ``__inlined_source__``; ``__wrapped__`` is the original.
Without the source of the running code (a build without ``.py`` files, or a file
edited since it was imported: :func:`source_of`) the original function is used
unchanged: the same results, only slower.

>>> from rigidmotion.bodies.equations import FusedRates
>>> source = inlined_source(FusedRates.rates)  # the kernels' bodies written in, renamed
>>> "rotate(" in source, "rotate_3_cx = qy * fz - qz * fy" in source
(False, True)
"""

from __future__ import annotations

import ast
import builtins
import functools
import inspect
import itertools
import linecache
import textwrap
import threading
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from ..errors import InvalidValueError

__all__ = ["inline_calls", "inlined", "inlined_source", "source_of"]

_counter = itertools.count()
#: Held while a decorated method is generated on its first look-up (see :class:`inlined`).
_GENERATING = threading.RLock()


def inlined(*kernels: Callable[..., Any]) -> Callable[[Callable[..., Any]], Any]:
    """Decorator of a method: :func:`inline_calls` of it with ``kernels``, made at its first look-up.

    Until then the class holds a descriptor; the first look-up (on the class or an
    instance) generates the function (some 10-30 ms) and puts it in the class in its
    place, so importing the module costs nothing and every later call is a plain method.
    """

    def decorate(function: Callable[..., Any]) -> _LazyInlined:
        return _LazyInlined(function, kernels)

    return decorate


class _LazyInlined:
    """A class attribute that becomes ``inline_calls(function, kernels)`` when first looked up."""

    def __init__(self, function: Callable[..., Any], kernels: tuple[Callable[..., Any], ...]) -> None:
        self.function, self.kernels = function, kernels
        self.__wrapped__ = function  # (inspect.unwrap of the class's attribute: the original, ungenerated)
        self.owner: Any = None
        self.name = function.__name__

    def __set_name__(self, owner: type, name: str) -> None:
        self.owner, self.name = owner, name

    def __get__(self, obj: Any, objtype: Any = None) -> Any:
        with _GENERATING:  # one generation, whichever thread looks it up first
            if self.owner is not None and self.owner.__dict__.get(self.name) is not self:
                generated = self.owner.__dict__[self.name]  # another thread's, while this one waited
            else:
                generated = inline_calls(self.function, self.kernels)
                if self.owner is not None:
                    setattr(self.owner, self.name, generated)
        return generated.__get__(obj, objtype)


def inline_calls(function: Callable[..., Any], kernels: Iterable[Callable[..., Any]],
                 known: Mapping[str, Any] | None = None) -> Callable[..., Any]:  # fmt: skip
    """``function`` with every statement-level call of one of ``kernels`` replaced by its body.

    ``known`` specializes it: each key is an attribute of a parameter as written in the
    source (``"self.short"``), each value (None, a bool, an int or a str) the value that
    attribute has whenever the generated function is called, which the caller guarantees
    (the generated function does not check it). Every load of such an attribute is
    written as its value and the tests it decides are folded before the kernels are
    inlined: ``not``, ``is``/``is not``/``==``/``!=`` between two constants, ``if`` and
    ``a if c else b`` on a constant (the branch taken written in place), and the
    statements after a ``return`` dropped. A branch not taken is one that would not
    have run: the operations that run, and so the results, are those of the original.

    Raises InvalidValueError if ``function`` or a kernel is of a form the inliner does not
    take (a closure, a kernel with ``*args``, a ``return`` inside a loop, a path without
    ``return``), or for a ``known`` key that is not a parameter's attribute or is assigned
    in ``function``: a mistake in the library's source.
    """
    source = source_of(function)
    if source is None:
        return function  # no source to work from: the original, with the same results
    inliner = _Inliner(function, tuple(kernels), dict(known or {}))
    try:
        text = inliner.generate(source)
    except _StaleSourceError:
        return function
    filename = f"<inlined {function.__module__}.{function.__qualname__}-{next(_counter)}>"
    linecache.cache[filename] = (len(text), None, text.splitlines(True), filename)
    namespace: dict[str, Any] = {}
    exec(compile(text, filename, "exec", dont_inherit=True), function.__globals__, namespace)
    result = namespace["_make_inlined"](*inliner.free.values())
    result.__defaults__ = function.__defaults__
    result.__kwdefaults__ = function.__kwdefaults__
    functools.update_wrapper(result, function)
    result.__inlined_source__ = text
    return result


def source_of(function: Callable[..., Any]) -> str | None:
    """The source of ``function`` (dedented) if it is the source of the running code, else None.

    None when there is no source file, or when the file has changed since the function
    was compiled (an edited install): the file is compiled again and the function's
    bytecode, constants and names compared with those of the function defined at its line.
    The function's lines are found in the file's syntax tree (parsed once per file), from
    its first decorator to its last statement: ``inspect.getsource`` would tokenize the
    file, about 10 times slower, which a process's first body waited for.
    """
    code = getattr(function, "__code__", None)
    try:
        filename = inspect.getsourcefile(function)
    except TypeError:
        return None
    if code is None or filename is None:
        return None
    linecache.checkcache(filename)  # the file as it is now, not as first read
    text = "".join(linecache.getlines(filename))
    module = _compiled_file(filename, text)
    found = None if module is None else _code_at(module, code.co_name, code.co_firstlineno)
    if found is None or not _same_code(found, code):
        return None
    key = code.co_name, code.co_firstlineno
    node = _definitions(filename, text).get(key) or _nested_definition(_parsed_file(filename, text), key)
    if node is None:
        return None
    lines = text.splitlines(True)[code.co_firstlineno - 1 : node.end_lineno]
    return textwrap.dedent("".join(lines))


@functools.lru_cache(maxsize=8)
def _definitions(filename: str, text: str) -> dict[tuple[str, int], Any]:
    """The file's module-level functions and methods by (name, first line: of the first decorator,
    as in code objects); a nested function is looked for only when asked (:func:`_nested_definition`:
    walking the whole tree costs more than the rest of a generation)."""
    found = {}
    tree = _parsed_file(filename, text)
    scopes = [tree.body] if tree is not None else []
    for body in scopes:
        for node in body:
            if isinstance(node, ast.ClassDef):
                scopes.append(node.body)
            elif isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
                found[node.name, first] = node
    return found


def _same_code(a: Any, b: Any) -> bool:
    """Whether two code objects compute the same: bytecode, constants and names."""
    return (a.co_code, a.co_consts, a.co_names, a.co_varnames) == (
        b.co_code,
        b.co_consts,
        b.co_names,
        b.co_varnames,
    )


def _nested_definition(tree: Any, key: tuple[str, int]) -> Any:
    """The function definition ``key`` (name, first line) anywhere in ``tree``, or None."""
    for node in ast.walk(tree) if tree is not None else ():
        functional = isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
        if functional and (node.name, min([node.lineno, *(d.lineno for d in node.decorator_list)])) == key:
            return node
    return None


@functools.lru_cache(maxsize=8)
def _parsed_file(filename: str, text: str) -> Any:
    """The syntax tree of a file's text, None if it does not parse."""
    try:
        return ast.parse(text, filename)
    except (SyntaxError, ValueError):
        return None


@functools.lru_cache(maxsize=8)
def _compiled_file(filename: str, text: str) -> Any:
    """The code of a file's text (compiled from its tree), None if it does not compile."""
    tree = _parsed_file(filename, text)
    try:
        return None if tree is None else compile(tree, filename, "exec", dont_inherit=True)
    except (SyntaxError, ValueError):
        return None


def _code_at(code: Any, name: str, line: int) -> Any:
    """The code object named ``name`` defined at ``line`` in ``code`` (searched recursively), or None."""
    for const in code.co_consts:
        if hasattr(const, "co_code"):
            if const.co_name == name and const.co_firstlineno == line:
                return const
            found = _code_at(const, name, line)
            if found is not None:
                return found
    return None


class _StaleSourceError(Exception):
    """A kernel's source on disk is not that of the running kernel (see :func:`source_of`)."""


def inlined_source(function: Callable[..., Any]) -> str | None:
    """The source :func:`inline_calls` generated for ``function``, or None if it is not inlined."""
    return getattr(function, "__inlined_source__", None)


def _clone(node: Any) -> Any:
    """A copy of an AST node, a list of them or a leaf value (``copy.deepcopy`` without its memo)."""
    if isinstance(node, ast.AST):
        copied = type(node)(
            **{field: _clone(getattr(node, field)) for field in node._fields if hasattr(node, field)}
        )
        for attribute in node._attributes:
            if hasattr(node, attribute):
                setattr(copied, attribute, getattr(node, attribute))
        return copied
    if isinstance(node, list):
        return [_clone(item) for item in node]
    return node  # str, int, float, None, ...: immutable


def _stored_names(nodes: list[ast.stmt]) -> set[str]:
    return {
        node.id for stmt in nodes for node in ast.walk(stmt) if isinstance(node, ast.Name)
        and isinstance(node.ctx, ast.Store)
    }  # fmt: skip


def _has_return(node: ast.AST) -> bool:
    return any(isinstance(child, ast.Return) for child in ast.walk(node))


def _function_node(function: Callable[..., Any], source: str) -> ast.FunctionDef:
    tree = ast.parse(source)
    node = tree.body[0] if len(tree.body) == 1 else None
    if not isinstance(node, ast.FunctionDef):
        raise InvalidValueError(f"cannot inline into {function!r}: its source is not one function definition")
    return node


class _Inliner:
    """One generation: the caller, the kernels by identity and the closure variables bound."""

    def __init__(self, function: Callable[..., Any], kernels: tuple[Callable[..., Any], ...],
                 known: dict[str, Any]) -> None:  # fmt: skip
        if function.__code__.co_freevars:
            raise InvalidValueError(
                f"cannot inline into {function.__qualname__}: it has free variables "
                f"{function.__code__.co_freevars} (a closure, or super())"
            )
        self.function = function
        self.kernels = {id(kernel): kernel for kernel in kernels}
        self.known = known
        self.free: dict[str, Any] = {}  # closure variable name -> object
        self.uses = itertools.count(1)
        self.parsed: dict[int, str] = {}  # kernel -> its source
        self.active: list[int] = []  # the kernels being inlined (a recursive call is left as a call)
        self.taken: set[str] = set()  # the caller's names, which no generated name may take

    # -- the caller ---------------------------------------------------------------------------
    def generate(self, source: str) -> str:
        node = _function_node(self.function, source)
        node.decorator_list = []
        node.returns = None  # annotations are the original's (copied by update_wrapper)
        for arg in (*node.args.posonlyargs, *node.args.args, *node.args.kwonlyargs):
            arg.annotation = None
        for arg in (node.args.vararg, node.args.kwarg):
            if arg is not None:
                arg.annotation = None
        params = {arg.arg for arg in ast.walk(node.args) if isinstance(arg, ast.arg)}
        self.taken = params | {name.id for name in ast.walk(node) if isinstance(name, ast.Name)}
        if self.known:
            node.body = _Fold(self.function, self.known, params).block(node.body)
        caller_locals = params | _stored_names(node.body)
        globals_ = self.function.__globals__

        def resolve(name: str) -> Any:
            if name in caller_locals:
                return None
            return globals_.get(name, getattr(builtins, name, None))

        node.body = self.expand(node.body, resolve)
        factory = ast.FunctionDef(
            name="_make_inlined",
            args=ast.arguments(
                posonlyargs=[],
                args=[ast.arg(arg=name) for name in self.free],
                kwonlyargs=[],
                kw_defaults=[],
                defaults=[],
            ),
            body=[node, ast.Return(value=ast.Name(id=node.name, ctx=ast.Load()))],
            decorator_list=[],
        )
        module = ast.fix_missing_locations(
            ast.Module(body=[factory], type_ignores=[])
        )  # unparse reads lineno
        return ast.unparse(module) + "\n"

    # -- statements ---------------------------------------------------------------------------
    def expand(self, body: list[ast.stmt], resolve: Callable[[str], Any]) -> list[ast.stmt]:
        """``body`` with every statement-level kernel call inlined (recursively in blocks)."""
        out: list[ast.stmt] = []
        for stmt in body:
            call, sink = self._site(stmt, resolve)
            if call is not None:
                out.extend(self.inline(self.kernels[id(resolve(call.func.id))], call, sink))
                continue
            for field in ("body", "orelse", "finalbody"):
                block = getattr(stmt, field, None)
                if isinstance(block, list) and block and isinstance(block[0], ast.stmt):
                    setattr(stmt, field, self.expand(block, resolve))
            for handler in getattr(stmt, "handlers", ()):
                handler.body = self.expand(handler.body, resolve)
            out.append(stmt)
        return out

    def _site(self, stmt: ast.stmt, resolve: Callable[[str], Any]) -> tuple[Any, Any]:
        """``(call, sink)`` if ``stmt`` is an inlinable kernel call, else ``(None, None)``."""
        if isinstance(stmt, ast.Assign) and len(stmt.targets) == 1:
            target = stmt.targets[0]

            def sink(value: ast.expr) -> ast.stmt:
                return ast.Assign(targets=[_clone(target)], value=value)

        elif isinstance(stmt, ast.Return):

            def sink(value: ast.expr) -> ast.stmt:
                return ast.Return(value=value)

        elif isinstance(stmt, ast.Expr):

            def sink(value: ast.expr) -> ast.stmt:
                return ast.Expr(value=value)

        else:
            return None, None
        call = stmt.value
        if not (isinstance(call, ast.Call) and isinstance(call.func, ast.Name)):
            return None, None
        kernel = resolve(call.func.id)
        if id(kernel) not in self.kernels or id(kernel) in self.active:
            return None, None
        if any(isinstance(a, ast.Starred) for a in call.args):
            return None, None
        if call.keywords or len(call.args) != kernel.__code__.co_argcount:  # left as a call (as it fails)
            return None, None
        return call, sink

    # -- one call -----------------------------------------------------------------------------
    def _kernel_node(self, kernel: Callable[..., Any]) -> ast.FunctionDef:
        """A fresh tree of ``kernel`` (parsed again from its source: cheaper than copying a tree)."""
        if id(kernel) not in self.parsed:
            source = source_of(kernel)
            if source is None:  # then the original function is used (inline_calls)
                raise _StaleSourceError(kernel.__qualname__)
            args = _function_node(kernel, source).args
            if args.vararg or args.kwarg or args.posonlyargs or args.kwonlyargs or args.defaults:
                raise InvalidValueError(
                    f"cannot inline {kernel.__qualname__}: positional parameters only, no defaults"
                )
            self.parsed[id(kernel)] = source
        return _function_node(kernel, self.parsed[id(kernel)])

    def inline(self, kernel: Callable[..., Any], call: ast.Call, sink: Any) -> list[ast.stmt]:
        """The statements replacing ``call`` (a call of ``kernel``), ending in ``sink`` of its result."""
        node = self._kernel_node(kernel)
        prefix = f"{kernel.__name__}_{next(self.uses)}_"
        params = [arg.arg for arg in node.args.args]
        body = node.body
        if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
            body = body[1:]  # the docstring
        stored = _stored_names(body)
        arguments = dict(zip(params, call.args, strict=True))  # (_site: the same count, positional)
        before: list[ast.stmt] = []
        substitute: dict[str, ast.expr] = {}
        for name in params:  # in the order of the parameters: that of evaluation for positional calls
            value = arguments[name]
            if isinstance(value, ast.Constant) or (isinstance(value, ast.Name) and name not in stored):
                substitute[name] = value
            else:
                before.append(ast.Assign(targets=[ast.Name(id=prefix + name, ctx=ast.Store())], value=value))
        local = set(params) | stored
        clash = sorted(prefix + name for name in local if prefix + name in self.taken)
        if clash:
            raise InvalidValueError(f"cannot inline {kernel.__qualname__}: the caller has names {clash}")
        body = [_Rename(self, kernel, prefix, local, substitute).visit(stmt) for stmt in body]
        free = self.free
        self.active.append(id(kernel))
        body = self.expand(body, lambda name: free.get(name))  # kernels calling kernels
        self.active.pop()
        body = _tail(body, kernel)
        return before + [_Returns(sink).visit(stmt) for stmt in body]

    def bind_free(self, kernel: Callable[..., Any], name: str) -> ast.expr:
        """A kernel's global ``name``: its value if a number, else a closure variable bound to it."""
        globals_ = kernel.__globals__
        if name in globals_:
            value = globals_[name]
        elif hasattr(builtins, name):
            value = getattr(builtins, name)
        else:
            raise InvalidValueError(f"cannot inline {kernel.__qualname__}: global {name!r} is not defined")
        if type(value) in (float, int) and value >= 0 and value != float("inf"):
            # Written as its value: a number >= 0, finite (ast.unparse writes a negative number as
            # `-1.0`, which `-1.0 ** 2` would read as -(1.0 ** 2); inf and nan have no literal).
            return ast.Constant(value=value)
        closure = f"_inline_{name}"
        if closure in self.free and self.free[closure] is not value:
            raise InvalidValueError(
                f"cannot inline {kernel.__qualname__}: two kernels' globals named {name!r} differ"
            )
        self.free[closure] = value
        return ast.Name(id=closure, ctx=ast.Load())


class _Rename(ast.NodeTransformer):
    """A kernel body's names: locals renamed, parameters substituted, globals bound."""

    def __init__(self, inliner: _Inliner, kernel: Any, prefix: str, local: set[str],
                 substitute: dict[str, ast.expr]) -> None:  # fmt: skip
        self.inliner, self.kernel, self.prefix = inliner, kernel, prefix
        self.local, self.substitute = local, substitute

    def visit_Name(self, node: ast.Name) -> ast.expr:
        if node.id in self.substitute:
            return _clone(self.substitute[node.id])
        if node.id in self.local:
            return ast.Name(id=self.prefix + node.id, ctx=node.ctx)
        return self.inliner.bind_free(self.kernel, node.id)

    def generic_visit(self, node: ast.AST) -> ast.AST:
        if isinstance(
            node,
            ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda | ast.ClassDef | ast.Global | ast.Nonlocal,
        ):
            raise InvalidValueError(
                f"cannot inline {self.kernel.__qualname__}: it defines a scope or declares a global"
            )
        return super().generic_visit(node)


class _Returns(ast.NodeTransformer):
    """Each ``return value`` (all in tail position, see :func:`_tail`) made the call site's sink."""

    def __init__(self, sink: Callable[[ast.expr], ast.stmt]) -> None:
        self.sink = sink

    def visit_Return(self, node: ast.Return) -> ast.stmt:
        return self.sink(node.value if node.value is not None else ast.Constant(value=None))


def _tail(body: list[ast.stmt], kernel: Any) -> list[ast.stmt]:
    """``body`` with every ``return`` ending its path: the statements after an ``if`` holding a
    ``return`` copied into both branches, dead code after a ``return`` dropped. Raises
    InvalidValueError for a path that ends without ``return`` or a ``return`` in a loop."""
    out: list[ast.stmt] = []
    for i, stmt in enumerate(body):
        if isinstance(stmt, ast.Return):
            out.append(stmt)
            return out
        if isinstance(stmt, ast.If) and _has_return(stmt):
            rest = body[i + 1 :]
            stmt.body = _tail(stmt.body + _clone(rest), kernel)
            stmt.orelse = _tail(stmt.orelse + _clone(rest), kernel)
            out.append(stmt)
            return out
        if _has_return(stmt):
            raise InvalidValueError(
                f"cannot inline {kernel.__qualname__}: a return inside a {type(stmt).__name__}"
            )
        out.append(stmt)
    raise InvalidValueError(f"cannot inline {kernel.__qualname__}: a path of it ends without return")


_KNOWN_TYPES = (type(None), bool, int, str)
_BLOCKS = ("body", "orelse", "finalbody", "handlers")


class _Fold(ast.NodeTransformer):
    """The caller's known attributes written as their values and the tests they decide folded
    (see :func:`inline_calls`)."""

    def __init__(self, function: Any, known: dict[str, Any], params: set[str]) -> None:
        self.function = function
        self.known: dict[tuple[str, str], Any] = {}
        for key, value in known.items():
            base, _, attribute = key.partition(".")
            negative = type(value) is int and value < 0  # unparsed as -1, which `-1 ** 2` would misread
            kind_ok = type(value) in _KNOWN_TYPES and not negative
            if base not in params or not attribute.isidentifier() or not kind_ok:
                raise InvalidValueError(
                    f"cannot specialize {function.__qualname__}: known {key!r}: {value!r} must be a "
                    f"parameter's attribute ('self.name') with a value None, a bool, an int >= 0 or a str"
                )
            self.known[base, attribute] = value

    def block(self, body: list[ast.stmt]) -> list[ast.stmt]:
        """A statement list folded: a decided ``if`` replaced by its branch, nothing after a ``return``."""
        out: list[ast.stmt] = []
        for stmt in body:
            for field, value in ast.iter_fields(stmt):  # its expressions (its blocks below)
                if field in _BLOCKS:
                    continue
                if isinstance(value, ast.AST):
                    setattr(stmt, field, self.visit(value))
                elif isinstance(value, list):
                    setattr(stmt, field, [self.visit(v) if isinstance(v, ast.AST) else v for v in value])
            if isinstance(stmt, ast.If) and isinstance(stmt.test, ast.Constant):
                out.extend(self.block(stmt.body if stmt.test.value else stmt.orelse))
            else:
                for field in ("body", "orelse", "finalbody"):
                    inner = getattr(stmt, field, None)
                    if isinstance(inner, list) and inner and isinstance(inner[0], ast.stmt):
                        folded = self.block(inner)
                        setattr(stmt, field, folded or ([] if field != "body" else [ast.Pass()]))
                for handler in getattr(stmt, "handlers", ()):
                    if handler.type is not None:
                        handler.type = self.visit(handler.type)
                    handler.body = self.block(handler.body) or [ast.Pass()]
                out.append(stmt)
            if out and isinstance(out[-1], ast.Return):
                break  # (the rest of the block is dead)
        return out

    def visit_Attribute(self, node: ast.Attribute) -> ast.expr:
        if isinstance(node.value, ast.Name) and (node.value.id, node.attr) in self.known:
            if not isinstance(node.ctx, ast.Load):
                raise InvalidValueError(
                    f"cannot specialize {self.function.__qualname__}: it assigns the known "
                    f"{node.value.id}.{node.attr}"
                )
            return ast.Constant(value=self.known[node.value.id, node.attr])
        return self.generic_visit(node)

    def visit_UnaryOp(self, node: ast.UnaryOp) -> ast.expr:
        node = self.generic_visit(node)
        if isinstance(node.op, ast.Not) and isinstance(node.operand, ast.Constant):
            return ast.Constant(value=not node.operand.value)
        return node

    def visit_Compare(self, node: ast.Compare) -> ast.expr:
        node = self.generic_visit(node)
        right = node.comparators[0]
        if len(node.ops) == 1 and isinstance(node.left, ast.Constant) and isinstance(right, ast.Constant):
            a, b, op = node.left.value, right.value, node.ops[0]
            decide = {ast.Is: lambda: a is b, ast.IsNot: lambda: a is not b, ast.Eq: lambda: a == b,
                      ast.NotEq: lambda: a != b}.get(type(op))  # fmt: skip
            if decide is not None:
                return ast.Constant(value=decide())
        return node

    def visit_IfExp(self, node: ast.IfExp) -> ast.expr:
        node.test = self.visit(node.test)
        if isinstance(node.test, ast.Constant):
            return self.visit(node.body if node.test.value else node.orelse)
        node.body, node.orelse = self.visit(node.body), self.visit(node.orelse)
        return node
