"""One unit convention for the CLI: SI units, named in a flag only where they are not SI
(``--slope-deg``, ``--step-length-mm``); the older SI-suffixed names still work."""

from __future__ import annotations

import argparse
import json

from dany import cli

SI_SUFFIXES = ("n", "ns", "s", "m", "nm", "kg", "rad", "hz")


def _actions(parser: argparse.ArgumentParser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                yield from _actions(sub)
        else:
            yield action


def test_no_flag_is_named_with_an_si_unit_and_every_number_says_its_unit() -> None:
    bad, unitless = [], []
    for a in _actions(cli.build_parser()):
        if not a.option_strings or a.option_strings[0] in ("-h", "--help"):
            continue
        primary = a.option_strings[0]
        if primary.rsplit("-", 1)[-1] in SI_SUFFIXES:
            bad.append(primary)
        if a.type is float and a.help and "[" not in a.help:
            unitless.append(primary)
    assert not bad, bad
    assert not unitless, unitless


def test_the_old_flag_names_are_the_same_flags(capsys) -> None:
    outs = []
    for noise, push in (("--noise", "--push"), ("--noise-n", "--push-ns")):
        args = ["walk", "--steps", "1", noise, "0.5", push, "0.05", "--push-step", "0", "--no-plots", "--json"]
        assert cli.main(args) == 0
        out = json.loads(capsys.readouterr().out)
        outs.append({k: out[k] for k in ("distance", "worst_margin", "push_impulse", "fell")})
    assert outs[0] == outs[1] and outs[0]["push_impulse"] == 0.05
