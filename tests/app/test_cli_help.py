"""The command line explains itself: help for every flag, defaults, choices, suggestions."""

import argparse

import pytest

from chutedyn.app.cli import build_parser


def _parsers(parser, name="chutedyn"):
    """Every (name, parser) pair below ``parser``, itself included."""
    yield name, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub, p in action.choices.items():
                yield from _parsers(p, f"{name} {sub}")


PARSERS = list(_parsers(build_parser()))


def _help(parser, action):
    return parser._get_formatter()._expand_help(action) if action.help else ""


def _mentions(text, default):
    if isinstance(default, list | tuple) and not default:
        return "default: none" in text or "default none" in text
    forms = {str(default)}
    if isinstance(default, float):
        forms |= {f"{default:g}", f"{default:g}".replace("e-0", "e-")}
    return any(f in text for f in forms)


@pytest.mark.parametrize(("name", "parser"), PARSERS, ids=[n for n, _ in PARSERS])
def test_every_action_has_help_with_default_and_choices(name, parser):
    text = parser.format_help()
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        what = f"{name} {'/'.join(action.option_strings) or action.dest}"
        h = _help(parser, action)
        assert h.strip(), f"{what}: no help"
        flag = isinstance(action, argparse._StoreTrueAction | argparse._StoreFalseAction)
        if action.option_strings and action.default is not None and not flag \
                and action.default is not argparse.SUPPRESS:
            assert "default" in h and _mentions(h, action.default), \
                f"{what}: help {h!r} does not give the default {action.default!r}"
        for choice in action.choices or ():
            assert str(choice) in text, f"{what}: choice {choice!r} not listed"


def test_top_help_says_what_it_is_and_lists_every_command(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["--help"])
    out = capsys.readouterr().out
    assert "pendulum" in out and "parachute" in out
    for name in ("analyze", "config", "derive", "modes", "simulate", "reproduce", "study",
                 "montecarlo", "identify", "examples"):
        assert f"\n    {name}" in out


@pytest.mark.parametrize(("argv", "hint"), [
    (["simulat"], "did you mean 'simulate'?"),
    (["simulate", "--case", "a", "--model", "multibody", "--out", "x.csv", "--untl", "3"],
     "did you mean --until?"),
    (["simulate", "--case", "a", "--model", "dumbel", "--out", "x.csv"],
     "did you mean 'dumbbell'?"),
    (["analyze", "--case", "a", "--unts", "si"], "did you mean --units?"),
    (["study", "mapp"], "did you mean 'map'?"),
    (["analyze", "--case", "a", "--units", "SI"], "did you mean 'si'?"),
])
def test_suggestion_is_on_stderr(capsys, argv, hint):
    with pytest.raises(SystemExit):
        build_parser().parse_args(argv)
    err = capsys.readouterr().err
    assert hint in err, err
