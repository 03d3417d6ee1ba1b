"""Safe YAML with the line of every key, and the checks every input file shares.

A file is read with :func:`read_text`, parsed by :func:`load_tree` into a :class:`Tree`
(plain data only: no objects from tags) that knows the line of every dotted key, and its
values are checked with :func:`number`, :func:`choice` and :func:`section`. Every problem
is a :class:`~racketopt.errors.ConfigError` that names the file, the line and the key.
Configs, batch studies and measurement files all go through here.
"""

from __future__ import annotations

import difflib
import math
import re
from pathlib import Path
from typing import Any

import yaml

from ..errors import ConfigError, shown
from .unit_slips import BENCH_QUANTITIES, bench_range, quantity_of, slip_hint
from .limits import MAX_INPUT_BYTES, MAX_NAME_BYTES, MAX_YAML_DEPTH, MAX_YAML_NODES

class Tree:
    """Parsed YAML data plus the line of every key (by dotted path)."""

    def __init__(self, data: Any, lines: dict[str, int], source: str):
        self.data, self.lines, self.source = data, lines, source

    def line(self, key: str) -> int | None:
        while key:
            if key in self.lines:
                return self.lines[key]
            key = key.rpartition(".")[0]
        return self.lines.get("", None)

    def error(self, key: str, message: str) -> ConfigError:
        return ConfigError(self.source, self.line(key), key, message)


_PLAIN_TAGS = ("tag:yaml.org,2002:map", "tag:yaml.org,2002:seq")


_MERGE_TAG = "tag:yaml.org,2002:merge"
_NUMBER_TAGS = ("tag:yaml.org,2002:int", "tag:yaml.org,2002:float")


class _Budget:
    """Counts the values a walk visits: aliases are expanded, so a few lines can name billions."""

    def __init__(self, source: str):
        self.nodes, self.source = 0, source

    def visit(self, node, path: str, depth: int):
        self.nodes += 1
        if self.nodes > MAX_YAML_NODES:
            raise ConfigError(self.source, node.start_mark.line + 1, path or "(top)",
                              f"more than {MAX_YAML_NODES:,} values (aliases counted each time they are "
                              "used): too large for an input file")
        if depth > MAX_YAML_DEPTH:
            raise ConfigError(self.source, node.start_mark.line + 1, path or "(top)",
                              f"nested deeper than {MAX_YAML_DEPTH} levels")


def _walk(loader: yaml.SafeLoader, node, path: str, lines: dict[str, int], budget: _Budget, depth: int = 0):
    source = budget.source
    budget.visit(node, path, depth)
    if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)) and node.tag not in _PLAIN_TAGS:
        raise ConfigError(source, node.start_mark.line + 1, path or "(top)",
                          f"tag {node.tag!r} is not allowed: a config holds plain data only")
    if isinstance(node, yaml.MappingNode):
        out: dict[str, Any] = {}
        for key_node, value_node in node.value:
            if key_node.tag == _MERGE_TAG:
                raise ConfigError(source, key_node.start_mark.line + 1, path or "(top)",
                                  "merge keys (<<) are not supported: write the keys out")
            key = _scalar(loader, key_node, path or "(top)", source)
            if not isinstance(key, str):
                raise ConfigError(source, key_node.start_mark.line + 1, path or "(top)",
                                  f"keys must be names, got {key!r}")
            sub = f"{path}.{key}" if path else key
            if key in out:
                raise ConfigError(source, key_node.start_mark.line + 1, sub, "duplicate key")
            lines[sub] = key_node.start_mark.line + 1
            out[key] = _walk(loader, value_node, sub, lines, budget, depth + 1)
        return out
    if isinstance(node, yaml.SequenceNode):
        items = []
        for i, item in enumerate(node.value):
            sub = f"{path}[{i}]"
            lines[sub] = item.start_mark.line + 1
            items.append(_walk(loader, item, sub, lines, budget, depth + 1))
        return items
    return _scalar(loader, node, path or "(top)", source)


def _scalar(loader: yaml.SafeLoader, node, key: str, source: str):
    """A scalar node as plain data; a tag without a safe constructor is an error at its line."""
    if not isinstance(node, yaml.ScalarNode):
        raise ConfigError(source, node.start_mark.line + 1, key, "keys must be names, not lists or mappings")
    if node.tag in _NUMBER_TAGS and node.style is None and ":" in node.value:  # YAML 1.1 base 60: 1:30 is 90
        raise ConfigError(source, node.start_mark.line + 1, key,
                          f"{node.value} reads as a YAML 1.1 base-60 number ({loader.construct_object(node)!r}): "
                          "write the number itself, or quote it if it is text")
    try:
        return loader.construct_object(node)
    except yaml.constructor.ConstructorError as exc:
        raise ConfigError(source, node.start_mark.line + 1, key,
                          f"not allowed: {(exc.problem or 'unknown tag').strip()}") from None
    except (ValueError, OverflowError) as exc:  # e.g. a timestamp out of range
        raise ConfigError(source, node.start_mark.line + 1, key, f"cannot read the value: {exc}") from None


def load_tree(text: str, source: str) -> Tree:
    """Parse YAML text into a :class:`Tree` of plain data with the line of every key.

    Parameters
    ----------
    text : str
        The YAML document (one document, a mapping at the top).
    source : str
        Its name in error messages (usually the path).

    Raises
    ------
    ConfigError
        Invalid YAML, tags that would build objects, merge keys, duplicate keys, keys that are
        not names, or a document beyond the size limits (values, nesting).
    """
    loader = yaml.SafeLoader(text)
    try:
        try:
            node = loader.get_single_node()
        except RecursionError:
            raise ConfigError(source, None, "", f"nested deeper than {MAX_YAML_DEPTH} levels") from None
        lines: dict[str, int] = {}
        data = {} if node is None else _walk(loader, node, "", lines, _Budget(source))
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark else None
        problem = (exc.problem or exc.context or "invalid YAML").strip()
        raise ConfigError(source, line, "", f"invalid YAML: {problem}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(source, None, "", f"invalid YAML: {exc}") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise ConfigError(source, 1, "", "a config must be a mapping of sections (model, simulation, ...)")
    return Tree(data, lines, source)


def number(tree: Tree, key: str, value: Any, *, positive=False, non_negative=False,
           integer=False, minimum=None, maximum=None, limit: str | None = None,
           hint_range: tuple[float, float] | None = None) -> float:
    """A checked number of an input: finite, and as asked positive, whole, within limits.

    Parameters
    ----------
    tree : Tree
        Where the value came from (for the error's file and line).
    key : str
        Its dotted key.
    value : object
        The value; numeric text ("1e-8", which YAML 1.1 reads as text) is accepted.
    positive, non_negative, integer : bool
        What else it must be.
    minimum, maximum : float, optional
        Its least and largest allowed values (a ``maximum`` is a size limit of
        :mod:`racketopt.config.limits` unless ``limit`` says what it is).
    limit : str, optional
        What the range is (``"the frame's length, racket.length_cm"``), named in the error
        instead of the size limit. A bench key given in the wrong unit (``balance_cm: 330``)
        also gets a hint (:func:`racketopt.config.unit_slips.slip_hint`).
    hint_range : tuple of float, optional
        Where the value in the other unit must land for that hint (default: the allowed range).

    Returns
    -------
    float or int
        ``int`` when ``integer``.
    """
    if isinstance(value, str):
        try:
            value = float(value)  # YAML 1.1 reads "1e-8" as text: accept it
        except ValueError:
            raise tree.error(key, f"must be a number (got {_short(value)})") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise tree.error(key, f"must be a number (got {_short(value)})")
    try:
        finite = math.isfinite(value)
    except OverflowError:  # an integer too large for a float
        raise tree.error(key, f"is out of range (a {len(str(abs(value)))}-digit number)") from None
    if not finite:
        raise tree.error(key, f"must be finite (got {value})")
    if integer:
        if float(value) != int(value):
            raise tree.error(key, f"must be a whole number (got {value})")
        value = int(value)
    if non_negative and value < 0:
        raise tree.error(key, f"must not be negative (got {value})")
    out_of_range = ((minimum is not None and value < minimum) or (maximum is not None and value > maximum)
                    or (positive and not value > 0))
    floor = minimum if minimum is not None else (0 if positive or non_negative else None)
    hint = slip_hint(key, value, *(hint_range or (floor, maximum))) if out_of_range else ""
    if positive and not value > 0:
        raise tree.error(key, f"must be positive (got {value}){hint}")
    if minimum is not None and value < minimum:
        raise tree.error(key, f"must be at least {minimum} (got {value})" + (f": {limit}" if limit else "") + hint)
    if maximum is not None and value > maximum:
        raise tree.error(key, f"must be at most {maximum:,} (got {value:,}): "
                         + (limit or "the size limit of racketopt (see the README, Limits)") + hint)
    return value


def bench_number(tree: Tree, key: str, value: Any, length_cm: float | None = None,
                 length_key: str = "racket.length_cm", **plain) -> float:
    """A checked bench number: mass [g], balance [cm from the butt], swingweight [kg cm²] or tension [lb].

    The range is :func:`racketopt.config.unit_slips.bench_range`'s for the quantity the key names
    (:func:`racketopt.config.unit_slips.quantity_of`: ``racket.spec.balance_cm``,
    ``design.constraints.balance_cm[0]``, ``design.constraints.spec.mass_g.target``), and the error
    says what it is; a value in the wrong unit gets a hint only when the converted value is a
    racket's. A key that names no bench quantity is checked by :func:`number` with ``plain``.

    Parameters
    ----------
    tree : Tree
        Where the value came from.
    key : str
        Its dotted key.
    value : object
        The value.
    length_cm : float, optional
        The frame's length [cm] (a balance must lie on it).
    length_key : str
        Where that length comes from, for the error.
    **plain
        :func:`number`'s checks for a key that names no bench quantity.
    """
    name = quantity_of(key)
    if name not in BENCH_QUANTITIES:
        return number(tree, key, value, **plain)
    b = bench_range(name, length_cm, length_key)
    return number(tree, key, value, positive=b.positive, minimum=b.minimum, maximum=b.maximum, limit=b.limit,
                  hint_range=b.plausible)


#: Characters a name may not hold: it becomes a folder name.
_UNSAFE_NAME = re.compile(r"[/\\\x00-\x1f\x7f]")


def safe_name(tree: Tree, value: Any, key: str = "name", default: str = "config") -> str:
    """A name that is one safe path component (it names the output folder ``results/<name>``).

    Text of 1 to 100 characters and at most :data:`MAX_NAME_BYTES` bytes in UTF-8 (no lone
    surrogates), without path separators or control characters, and not ``.`` or ``..``; None
    gives ``default``.
    """
    if value is None:
        return default
    if not isinstance(value, str):
        raise tree.error(key, f"must be text (got {_short(value)})")
    if not value or len(value) > 100:
        raise tree.error(key, f"must be 1 to 100 characters long (got {len(value)})")
    if _UNSAFE_NAME.search(value) or value in (".", "..") or value != value.strip():
        raise tree.error(key, f"{_short(value)} cannot name an output folder: use letters, digits, '-', '_', '.' "
                         "(no path separators, no '..')")
    try:
        size = len(value.encode("utf-8"))
    except UnicodeEncodeError as exc:
        raise tree.error(key, f"{_short(value)} is not valid text (a lone surrogate at character {exc.start}): it "
                         "cannot name an output folder") from None
    if size > MAX_NAME_BYTES:
        raise tree.error(key, f"is {size} bytes long in UTF-8: a folder name takes at most {MAX_NAME_BYTES} bytes "
                         "(the file system's 255, less room for the suffixes racketopt adds)")
    return value


def _short(value: Any) -> str:
    """``repr`` of a value for an error line, cut to 60 characters (:func:`racketopt.errors.shown`)."""
    return shown(value)


def unknown(given, allowed, what: str = "key") -> str:
    """``unknown key (did you mean X? allowed: ...)``: the message for a name not in ``allowed``, with the
    closest allowed name when one is close (:func:`difflib.get_close_matches`, its ratio at least 0.6)."""
    names = [str(a) for a in allowed]
    close = difflib.get_close_matches(str(given), names, n=1, cutoff=0.6)
    return f"unknown {what} ({f'did you mean {close[0]}? ' if close else ''}allowed: {', '.join(names)})"


def section(tree: Tree, data: dict, key: str, allowed: tuple[str, ...], required=False) -> dict:
    """The mapping at ``key`` (its last part looked up in ``data``), with only ``allowed`` keys.

    A missing or null section is ``{}`` unless ``required``.
    """
    value = data.get(key.rpartition(".")[2])
    if value is None:
        if required:
            raise tree.error(key, "is required")
        return {}
    if not isinstance(value, dict):
        raise tree.error(key, f"must be a mapping (got {type(value).__name__})")
    for k in value:
        if k not in allowed:
            raise tree.error(f"{key}.{k}", unknown(k, allowed))
    return value


def choice(tree: Tree, key: str, value: Any, choices) -> str:
    """``value`` if it is one of ``choices``, else a :class:`ConfigError` listing them."""
    if not isinstance(value, (str, int, float, type(None))) or value not in choices:
        raise tree.error(key, f"must be one of {', '.join(choices)} (got {_short(value)})")
    return value


def read_text(path: str | Path, limit: int = MAX_INPUT_BYTES) -> str:
    """The text of an input file (UTF-8, a byte-order mark allowed), at most ``limit`` bytes.

    Raises
    ------
    ConfigError
        A missing, unreadable, binary or too large file (a device such as /dev/zero is read
        only up to the limit).
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise ConfigError(str(path), None, "", "is a folder, not a file")
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except FileNotFoundError:
        raise ConfigError(str(path), None, "", "no such file") from None
    except (OSError, ValueError) as exc:
        raise ConfigError(str(path), None, "", f"cannot read: {exc}") from None
    if len(data) > limit:
        raise ConfigError(str(path), None, "", f"larger than {limit // (1024 * 1024)} MiB: too large for an input file")
    if b"\x00" in data:
        raise ConfigError(str(path), None, "", "holds NUL bytes: not a text file")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise ConfigError(str(path), None, "", f"is not UTF-8 text ({exc.reason} at byte {exc.start})") from None


def plain_data(obj, key: str, source: str):
    """A copy of script data as YAML would give it: dicts, lists, text, numbers, booleans, None."""
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            if not isinstance(k, str):
                raise ConfigError(source, None, key or "(top)", f"keys must be names, got {k!r}")
            out[k] = plain_data(v, f"{key}.{k}" if key else k, source)
        return out
    if isinstance(obj, (list, tuple)):
        return [plain_data(v, f"{key}[{i}]", source) for i, v in enumerate(obj)]
    if hasattr(obj, "tolist") and not isinstance(obj, (str, bytes)):  # numpy scalars and arrays
        return plain_data(obj.tolist(), key, source)
    if obj is None or isinstance(obj, (str, bool, int, float)):
        return obj
    raise ConfigError(source, None, key, f"{type(obj).__name__} is not plain data (text, number, list, mapping)")


def as_numbers(value):
    """``value`` with its numbers as numbers, recursively through lists and mappings.

    Numeric text (``"1e5"``, which YAML 1.1 reads as text) becomes a float, numpy numbers
    Python numbers; other text, booleans and None stay as they are.
    """
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, str):
        text = value.strip()
        if text and set(text) <= set("0123456789+-.eE") and any(c.isdigit() for c in text):
            try:
                return float(text)
            except ValueError:
                return value
        return value
    if isinstance(value, (list, tuple)):
        return [as_numbers(v) for v in value]
    if isinstance(value, dict):
        return {str(k): as_numbers(v) for k, v in value.items()}
    return value
