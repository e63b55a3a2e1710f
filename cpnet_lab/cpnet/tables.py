"""Checking and storing the parts of a CP-net: domains, parent sets and conditional preference tables.

Every function here runs in time linear in the size of its input (plus the
number of CPT rows *given*), so a net of 20,000 variables or a domain of
100,000 values is built in well under a second.  A CPT is stored sparsely: a
dict from row index (mixed radix of the parents' value indices, first parent
slowest) to the preference order as a tuple of value indices, best first.  A
complete table must list every row, so its full size is checked against
:data:`MAX_CPT_ROWS` before anything is allocated; an incomplete table stores
only the rows it is given, whatever its full size.

These are the building blocks of :class:`cpnet_lab.cpnet.network.CPNet`; use
that class rather than these functions.
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping, Sequence

import numpy as np

from cpnet_lab.errors import CPNetError

__all__ = ["MAX_CPT_ROWS", "check_name", "check_value", "check_flag", "format_condition", "build_domains",
           "build_parents", "build_rows", "positions", "var_index", "value_index", "as_count"]

#: Largest number of rows a *complete* CPT may have (the product of its parents'
#: domain sizes), checked before any row is stored: a variable with 21 binary
#: parents (2,097,152 rows) is refused.  Incomplete nets store only the rows given.
MAX_CPT_ROWS = 1 << 20


def check_name(var, what="variable name"):
    """Return ``var`` if it is a non-empty string, else raise :class:`CPNetError` naming it."""
    if not isinstance(var, str) or not var:
        raise CPNetError(f"{what} must be a non-empty string, got {var!r}")
    return var


def check_value(var, value):
    """Return a domain value as stored: an int (not a bool) or a str."""
    if type(value) in (int, str):
        return value
    if isinstance(value, (bool, np.bool_)):
        raise CPNetError(f"domain of {var!r}: value {value!r} is a bool; use 0/1 or strings")
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, str):
        return value
    raise CPNetError(f"domain of {var!r}: value {value!r} must be an int or a string, "
                     f"not {type(value).__name__}")


def check_flag(value, name):
    """Return ``value`` as a bool if it is one (NumPy bools too); refuse anything else."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise CPNetError(f"{name} must be True or False, got {value!r}")


def format_condition(condition: Mapping) -> str:
    """``{"A": 1, "B": "x"}`` -> ``"{A=1, B='x'}"`` for messages."""
    if not condition:
        return "{}"
    return "{" + ", ".join(f"{p}={v!r}" for p, v in condition.items()) + "}"


def _is_list(obj):
    if type(obj) in (list, tuple):
        return True
    return not isinstance(obj, (str, bytes, Mapping)) and isinstance(obj, (Sequence, np.ndarray))


def build_domains(domains):
    """Check ``{var: [values]}``; return ``(variables, doms, val_index)``.

    ``doms[i]`` is the tuple of values of variable ``i`` and ``val_index[i]``
    maps a value to its position.  Refuses empty or duplicated domains, bools
    and values that are neither ints nor strings.
    """
    if not isinstance(domains, Mapping):
        raise CPNetError(f"domains must be a mapping {{var: [values]}}, got {type(domains).__name__}")
    if not domains:
        raise CPNetError("domains is empty: a CP-net needs at least one variable")
    variables, doms, val_index = [], [], []
    for var, values in domains.items():
        check_name(var)
        if not _is_list(values):
            raise CPNetError(f"domain of {var!r} must be a list of values, got {values!r}")
        values = tuple(check_value(var, v) for v in values)
        if not values:
            raise CPNetError(f"domain of {var!r} is empty")
        index = {v: k for k, v in enumerate(values)}
        if len(index) != len(values):
            seen = set()
            twice = next(v for v in values if v in seen or seen.add(v))
            raise CPNetError(f"domain of {var!r} lists value {twice!r} twice")
        variables.append(var)
        doms.append(values)
        val_index.append(index)
    return tuple(variables), tuple(doms), tuple(val_index)


def build_parents(parents, index, sizes, incomplete):
    """Check ``{var: [parents]}``; return ``(par, mult, nrows)``.

    ``par[i]`` are the parents' indices, ``mult[i]`` the mixed-radix
    multipliers of the row index and ``nrows[i]`` the full table size.  For a
    complete net a table larger than :data:`MAX_CPT_ROWS` is refused here,
    before any row is stored.
    """
    if not isinstance(parents, Mapping):
        raise CPNetError(f"parents must be a mapping {{var: [parents]}}, got {type(parents).__name__}")
    variables = list(index)
    par = [()] * len(variables)
    for var, plist in parents.items():
        i = var_index(index, var, "parents")
        if not _is_list(plist):
            raise CPNetError(f"parents of {var!r} must be a list of variables, got {plist!r}")
        idx = []
        for p in plist:
            j = var_index(index, p, f"parents of {var!r}")
            if j == i:
                raise CPNetError(f"parents of {var!r}: a variable cannot be its own parent")
            idx.append(j)
        if len(set(idx)) != len(idx):
            twice = next(variables[j] for k, j in enumerate(idx) if j in idx[:k])
            raise CPNetError(f"parents of {var!r} list {twice!r} twice")
        par[i] = tuple(idx)
    mults, nrows = [], []
    for i, ps in enumerate(par):
        m, acc = [], 1
        for j in reversed(ps):
            m.append(acc)
            acc *= sizes[j]
        if acc > MAX_CPT_ROWS and not incomplete:
            raise CPNetError(f"cpt of {variables[i]!r}: {len(ps)} parent(s) make a table of {acc} rows, "
                             f"more than MAX_CPT_ROWS={MAX_CPT_ROWS}; a complete CPT that large cannot be "
                             f"given row by row (build with incomplete=True to store only the rows given)")
        mults.append(tuple(reversed(m)))
        nrows.append(acc)
    return tuple(par), tuple(mults), tuple(nrows)


def var_index(index, var, where):
    """Position of ``var`` in the net, or :class:`CPNetError` naming it and ``where``."""
    try:
        return index[var]
    except (KeyError, TypeError):
        raise CPNetError(f"{where}: unknown variable {var!r}; variables are {list(index)[:20]}"
                         f"{' …' if len(index) > 20 else ''}") from None


def value_index(var, dom_index, value, where):
    """Position of ``value`` in the domain of ``var``, or :class:`CPNetError` naming both."""
    try:
        return dom_index[value]
    except (KeyError, TypeError):
        values = list(dom_index)
        shown = f"{values[:20]}{' …' if len(values) > 20 else ''}"
        raise CPNetError(f"{where}: unknown value {value!r} for {var!r}; domain is {shown}") from None


def build_rows(cpt, net, incomplete):
    """Check ``{var: [rows]}``; return one sparse table per variable: ``{row index: order}``.

    ``net`` supplies ``variables``, ``_index``, ``_val_index``, ``_par``,
    ``_mult`` and ``_nrows`` (the net under construction).
    """
    if not isinstance(cpt, Mapping):
        raise CPNetError(f"cpt must be a mapping {{var: [rows]}}, got {type(cpt).__name__}")
    for var in cpt:
        var_index(net._index, var, "cpt")
    tables = []
    for i, var in enumerate(net.variables):
        given = cpt.get(var, ())
        if not _is_list(given):
            raise CPNetError(f"cpt of {var!r} must be a list of rows, got {given!r}")
        keys = tuple((net.variables[j], net._val_index[j], m) for j, m in zip(net._par[i], net._mult[i]))
        table = {}
        own = net._val_index[i]
        width = len(own)
        for r, row in enumerate(given):
            try:      # fast path for well-formed rows; anything unusual goes to _parse_row
                cond, prefer = row["if"], row["prefer"]
                if len(row) != 2 or len(cond) != len(keys) or type(prefer) not in (list, tuple):
                    raise TypeError
                k = 0
                for p, index, m in keys:
                    k += index[cond[p]] * m
                order = tuple([own[v] for v in prefer])
                if len(order) != width or len(set(order)) != width:
                    raise TypeError
            except (KeyError, TypeError, IndexError):
                k, order = _parse_row(net, i, r, row, keys)
            if k in table:
                kind = "duplicate" if table[k] == order else "contradictory"
                raise CPNetError(f"cpt of {var!r}, row {r}: {kind} row for condition "
                                 f"{format_condition(row['if'])}")
            table[k] = order
        if not incomplete and len(table) < net._nrows[i]:
            k = next(k for k in range(net._nrows[i]) if k not in table)
            raise CPNetError(f"cpt of {var!r}: no row for condition "
                             f"{format_condition(net._condition(i, k))} "
                             f"({net._nrows[i] - len(table)} of {net._nrows[i]} rows missing); "
                             f"build with incomplete=True to allow missing rows")
        tables.append(table)
    return tuple(tables)


def _parse_row(net, i, r, row, keys):
    """``(row index, order)`` of one CPT row; ``keys`` = (parent name, its value index, multiplier)."""
    if (type(row) is dict or isinstance(row, Mapping)) and len(row) == 2 and "if" in row and "prefer" in row:
        cond, prefer = row["if"], row["prefer"]
        if (type(cond) is dict or isinstance(cond, Mapping)) and len(cond) == len(keys):
            try:
                k = 0
                for p, index, m in keys:
                    k += index[cond[p]] * m
                own = net._val_index[i]
                order = tuple([own[v] for v in prefer]) if type(prefer) in (list, tuple) else None
            except (KeyError, TypeError):
                order = None
            if order is not None and len(order) == len(own) and len(set(order)) == len(own):
                return k, order
    return _row_error(net, i, r, row)


def _row_error(net, i, r, row):
    """Raise the precise error for a CPT row the fast path refused (or return it if it is valid after all)."""
    var = net.variables[i]
    where = f"cpt of {var!r}, row {r}"
    if not isinstance(row, Mapping) or set(row) != {"if", "prefer"}:
        raise CPNetError(f"{where}: a row must be a mapping with exactly the keys "
                         f"'if' and 'prefer', got {row!r}")
    cond, prefer = row["if"], row["prefer"]
    if not isinstance(cond, Mapping):
        raise CPNetError(f"{where}: 'if' must be a mapping {{parent: value}}, got {cond!r}")
    ps = net._par[i]
    parent_names = [net.variables[j] for j in ps]
    for p in cond:
        j = var_index(net._index, p, where)
        if j not in ps:
            raise CPNetError(f"{where}: condition on {p!r}, which is not a parent of {var!r} "
                             f"(parents: {parent_names})")
    missing = [p for p in parent_names if p not in cond]
    if missing:
        raise CPNetError(f"{where}: condition {format_condition(cond)} does not assign parent(s) {missing}")
    k = 0
    for j, m in zip(ps, net._mult[i]):
        p = net.variables[j]
        k += value_index(p, net._val_index[j], cond[p], where) * m
    if not _is_list(prefer):
        raise CPNetError(f"{where}: 'prefer' must be a list of values, got {prefer!r}")
    own = net._val_index[i]
    order = tuple(value_index(var, own, v, where) for v in prefer)
    if len(order) != len(own) or len(set(order)) != len(own):
        shown = list(prefer)[:20]
        raise CPNetError(f"{where}: 'prefer' {shown}{' …' if len(prefer) > 20 else ''} is not a "
                         f"permutation of the domain of {var!r} ({len(own)} values)")
    return k, order


def positions(order, cache=None):
    """Inverse permutation of a preference order: ``pos[value index] = rank`` (0 = best).

    ``cache`` (a dict) shares one tuple between equal orders.
    """
    if cache is not None:
        found = cache.get(order)
        if found is None:
            found = cache[order] = positions(order)
        return found
    pos = [0] * len(order)
    for rank, v in enumerate(order):
        pos[v] = rank
    return tuple(pos)


def as_count(value, name, minimum=0, allow_none=False):
    """Return ``value`` as an int if it is a whole number (not a bool, not a string) >= ``minimum``."""
    if value is None and allow_none:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        kind = "None or " if allow_none else ""
        raise CPNetError(f"{name} must be {kind}an int >= {minimum}, got {value!r} "
                         f"({type(value).__name__})")
    if value < minimum:
        raise CPNetError(f"{name} must be at least {minimum}, got {value!r}")
    return int(value)
