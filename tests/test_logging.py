"""Log categories are declared and honoured: warnings and errors always,
events and per-step lines only when asked for."""

import pytest
from fmpy.fmi1 import FMICallException

from mrbd.fmi_logging import MESSAGES


def categories_of(d):
    return [m[2] for m in MESSAGES if m[0] == d.name]


def test_events_are_logged_only_with_debug_logging(make_instance):
    quiet = make_instance("quiet")
    quiet.initialize({"speed": 10 / 3.6})
    quiet.run(1.0, 1e-2, ["battery.z"])
    assert quiet.messages() == []

    chatty = make_instance("chatty", logging_on=True)
    chatty.initialize({"speed": 10 / 3.6})
    chatty.run(1.0, 1e-2, ["battery.z"])
    events = [t for t, c in zip(chatty.messages(), categories_of(chatty)) if c == "logEvents"]
    assert any(t.startswith("initialised at t = 0 s") for t in events), events
    # 10 km/h: the rear wheel (wheelbase 2.25 m) reaches the road at 0.81 s.
    assert any("rear wheel reached the road at t = 0.81" in t for t in events), events
    assert categories_of(chatty).count("logAll") == 100


def test_categories_can_be_chosen_by_name(make_instance):
    d = make_instance("chosen")
    d.fmu.setDebugLogging(True, ["logAll"])
    d.initialize({})
    d.run(0.05, 1e-2, ["battery.z"])
    assert set(categories_of(d)) == {"logAll"}
    with pytest.raises(FMICallException):
        d.fmu.setDebugLogging(True, ["noSuchCategory"])
    assert any('unknown log category "noSuchCategory"' in t for t in d.messages())


def test_paper_units_logs_a_warning(make_instance):
    d = make_instance("paper-units")
    d.initialize({"mre.parameterSet": 3})
    warnings = [m for m in MESSAGES if m[0] == d.name and m[2] == "logStatusWarning"]
    assert len(warnings) == 1 and warnings[0][1] == 1  # fmi2Warning
    assert "paper_units" in warnings[0][3] and "sag" in warnings[0][3]
