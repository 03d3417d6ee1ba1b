"""The shared YAML layer: plain data only, the line of every key, one-line errors."""

from __future__ import annotations

import pytest

from racketopt.config.yamltree import Tree, choice, load_tree, number, plain_data, section
from racketopt.errors import ConfigError


def test_lines_of_nested_keys_and_list_items():
    tree = load_tree("a:\n  b: 1\n  c:\n    - 2\n    - 3\n", "f.yaml")
    assert tree.line("a.b") == 2 and tree.line("a.c[1]") == 5
    assert tree.line("a.b.unknown") == 2  # falls back to the nearest known parent
    err = tree.error("a.c[1]", "bad")
    assert str(err) == "f.yaml:5: a.c[1]: bad"


@pytest.mark.parametrize("text, message", [
    ("a: 1\na: 2\n", "duplicate key"),
    ("a: !!python/object:os.system x\n", "not allowed"),
    ("- 1\n- 2\n", "must be a mapping"),
    ("a: [1, 2\n", "invalid YAML"),
])
def test_bad_yaml_is_one_config_error(text, message):
    with pytest.raises(ConfigError) as e:
        load_tree(text, "f.yaml")
    assert message in str(e.value) and "\n" not in str(e.value)


def test_number_checks():
    tree = Tree({}, {"k": 3}, "f.yaml")
    assert number(tree, "k", "1e-8") == 1e-8  # YAML 1.1 reads it as text
    assert number(tree, "k", 4.0, integer=True) == 4
    for value, kw, text in [("x", {}, "must be a number"), (True, {}, "must be a number"),
                            (float("inf"), {}, "must be finite"), (0.0, {"positive": True}, "must be positive"),
                            (-1, {"non_negative": True}, "must not be negative"),
                            (2.5, {"integer": True}, "whole number"), (1, {"minimum": 3}, "at least 3")]:
        with pytest.raises(ConfigError, match=text) as e:
            number(tree, "k", value, **kw)
        assert e.value.line == 3 and e.value.key == "k"


def test_section_and_choice():
    tree = Tree({"s": {"a": 1, "zz": 2}}, {}, "f.yaml")
    with pytest.raises(ConfigError, match="unknown key"):
        section(tree, tree.data, "s", ("a",))
    assert section(tree, tree.data, "missing", ("a",)) == {}
    with pytest.raises(ConfigError, match="is required"):
        section(tree, tree.data, "missing", ("a",), required=True)
    assert choice(tree, "c", "x", ("x", "y")) == "x"
    with pytest.raises(ConfigError, match="must be one of"):
        choice(tree, "c", "z", ("x", "y"))


def test_plain_data_rejects_objects():
    assert plain_data({"a": (1, 2)}, "", "<dict>") == {"a": [1, 2]}
    with pytest.raises(ConfigError, match="not plain data"):
        plain_data({"a": object()}, "", "<dict>")


def test_an_unknown_key_close_to_an_allowed_one_gets_a_did_you_mean():
    from racketopt.config.yamltree import unknown

    assert unknown("tenison_lb", ("tension_lb", "head_size_in2")) == \
        "unknown key (did you mean tension_lb? allowed: tension_lb, head_size_in2)"
    assert unknown("colour", ("lower", "upper", "start")) == "unknown key (allowed: lower, upper, start)"


@pytest.mark.parametrize("text, key, hint", [
    ("racket:\n  lenght_cm: 68.6\n", "racket.lenght_cm", "did you mean length_cm?"),
    ("model:\n  parms: {}\n", "model.parms", "did you mean params?"),
    ("desing: {}\n", "desing", "did you mean design?"),
])
def test_a_config_s_misspelt_key_is_named_with_the_key_it_meant(tmp_path, text, key, hint):
    """A typo in a config names its line, its key and the key it was probably meant to be."""
    from racketopt.config import load

    path = tmp_path / "typo.yaml"
    path.write_text("name: typo\n" + text)
    with pytest.raises(ConfigError) as e:
        load(path)
    assert e.value.key == key and e.value.line == 3 - (text.count("\n") == 1) and hint in str(e.value)
