"""Schedule files: validation errors name the file and key; the CLI exits 2 with them."""

from __future__ import annotations

import datetime as dt

import pytest
from exhelpers import schedule_text

from domepilot.console.cli import main
from domepilot.console.errors import ShowFileError
from domepilot.console.exhibit.schedule import load_schedule

GOOD = schedule_text("Europe/Stockholm", """
[[show]]
name = "a"
show = "a.toml"
at = ["13:30", "10:00"]
days = ["Mon", "sat"]
[[show]]
name = "b"
show = "b.toml"
every_min = 45
from = "11:00"
until = "16:00"
[[show]]
name = "c"
show = "a.toml"
cron = "15 12 * * sun"
""")


def test_good_schedule_parses(write_schedule):
    s = load_schedule(write_schedule(GOOD))
    assert s.timezone.key == "Europe/Stockholm"
    a, b, c = s.entries
    assert a.at == (dt.time(10, 0), dt.time(13, 30)) and a.days == frozenset({0, 5})
    assert b.every_min == 45 and b.loop == (dt.time(11), dt.time(16))
    assert c.cron == "15 12 * * sun"
    assert s.idle.behavior == "orbit" and s.idle.options["target"] == "Earth"
    assert s.is_quiet(dt.datetime(2026, 6, 1, 23, 0)) and s.is_quiet(dt.datetime(2026, 6, 2, 8))
    assert not s.is_quiet(dt.datetime(2026, 6, 2, 9, 0))


@pytest.mark.parametrize("change, key", [
    (("timezone = \"Europe/Stockholm\"", "timezone = \"Europe/Stokholm\""), "timezone"),
    (("every_min = 45", "every_min = 0"), "show[1].every_min"),
    (("every_min = 45", "every_min = \"often\""), "show[1].every_min"),
    (("until = \"16:00\"", "until = \"10:00\""), "show[1].until"),
    (("at = [\"13:30\", \"10:00\"]", "at = [\"13:30\", \"25:00\"]"), "show[0].at[1]"),
    (("days = [\"Mon\", \"sat\"]", "days = [\"Mon\", \"someday\"]"), "show[0].days"),
    (("cron = \"15 12 * * sun\"", "cron = \"61 12 * * sun\""), "show[2].cron"),
    (("name = \"c\"", "name = \"a\""), "show[2].name"),
    (("behavior = \"orbit\"", "behaviour = \"orbit\""), "idle.behaviour"),
    (("until = \"09:00\"", "until = \"18:00\""), "quiet[0].until"),
    (("[[show]]\nname = \"b\"", "[[show]]\nwhen = 3\nname = \"b\""), "show[1].when"),
])
def test_errors_name_file_and_key(write_schedule, change, key):
    text = GOOD.replace(*change)
    assert text != GOOD
    path = write_schedule(text)
    with pytest.raises(ShowFileError) as info:
        load_schedule(path)
    assert info.value.key == key
    assert str(path) in str(info.value) and repr(key) in str(info.value)


def test_two_rules_in_one_entry_is_an_error(write_schedule):
    path = write_schedule(GOOD.replace("at = [\"13:30\", \"10:00\"]",
                                       "at = [\"13:30\"]\ncron = \"0 * * * *\""))
    with pytest.raises(ShowFileError, match="exactly one of"):
        load_schedule(path)


def test_cli_exits_2_naming_file_and_key(write_schedule, capsys):
    path = write_schedule(GOOD.replace("every_min = 45", "every_min = -5"))
    assert main(["exhibit", str(path), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and "show[1].every_min" in err


def test_cli_missing_show_file_exits_2(write_schedule, capsys):
    path = write_schedule(GOOD.replace("show = \"b.toml\"", "show = \"nowhere.toml\""))
    assert main(["exhibit", str(path)]) == 2
    err = capsys.readouterr().err
    assert "show[1].show" in err and "nowhere.toml" in err


def test_cli_bad_toml_names_line(write_schedule, capsys):
    path = write_schedule("timezone = \"UTC\"\n[[show]\n")
    assert main(["exhibit", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:2" in err


def test_print_unit(write_schedule, capsys):
    path = write_schedule(GOOD)
    assert main(["exhibit", str(path), "--print-unit", "--controller", "hid://16c0:05df"]) == 0
    unit = capsys.readouterr().out
    assert "Type=notify" in unit and "WatchdogSec=" in unit and "Restart=on-failure" in unit
    exec_line = next(line for line in unit.splitlines() if line.startswith("ExecStart="))
    assert f"exhibit {path.resolve()}" in exec_line and "--controller hid://16c0:05df" in exec_line


def test_shipped_schedule_is_valid():
    from pathlib import Path

    from domepilot.console.exhibit.schedule import verify_show_files

    root = Path(__file__).resolve().parents[2]
    paths = sorted((root / "shows" / "schedules").glob("*.toml"))
    assert paths, "no shipped schedule"
    for path in paths:
        s = load_schedule(path)
        assert s.entries
        verify_show_files(s)
