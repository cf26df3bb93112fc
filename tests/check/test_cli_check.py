"""`hexafz check` conventions: formats, exit codes, selection, configuration, suppressions,
explicit file arguments, directories of several controllers and single-file controllers."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from checkhelp import INPUTS, OUTPUTS, RULES, SINGLE, run_cli, write_demo

# a rule name used twice (W204) and a rule naming an unknown term (E201); with an error the
# model is not built, so the model checks (W4xx) stay silent
BAD_RULES = RULES + "R3 if e is P then u is P\nR5 if e is PP then u is P\n"
# one unused input term: a warning only (W401, and W405 since Q has no rule)
WARN_INPUTS = INPUTS + "e Q -0.5 0 0 0.5\n"


def test_clean_controller_exit_0(tmp_path: Path) -> None:
    write_demo(tmp_path)
    r = run_cli(["check", "."], tmp_path)
    assert r.exit_code == 0
    assert r.stdout == ""
    assert r.stderr.strip() == "1 controller checked: 0 errors, 0 warnings"


def test_json_format(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    r = run_cli(["check", "--format", "json", "."], tmp_path)
    assert r.exit_code == 1
    doc = json.loads(r.stdout)
    diags = doc["diagnostics"]
    assert [(d["code"], d["line"], d["column"]) for d in diags] == [
        ("W204", 4, 1), ("E201", 5, 12)]
    e201 = diags[1]
    assert e201 == {
        "code": "E201", "name": "undefined-term", "severity": "error",
        "message": "'e' has no term 'PP'", "file": "fz_r_demo.fz", "line": 5, "column": 12,
        "end_line": 5, "end_column": 14, "hint": "did you mean 'P'?", "related": [],
    }
    assert diags[0]["related"] == [
        {"file": "fz_r_demo.fz", "line": 3, "column": 1, "message": "first used here"}]
    # machine formats print no summary line to stdout
    assert "checked" not in r.stdout


def test_sarif_format(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    r = run_cli(["check", "--format", "sarif", "."], tmp_path)
    assert r.exit_code == 1
    doc = json.loads(r.stdout)
    assert doc["version"] == "2.1.0"
    assert "sarif-2.1.0" in doc["$schema"]
    (run,) = doc["runs"]
    driver = run["tool"]["driver"]
    assert driver["name"] == "hexafz"
    rule_ids = [rule["id"] for rule in driver["rules"]]
    assert rule_ids == ["E201", "W204"]
    assert driver["rules"][0]["name"] == "undefined-term"
    assert driver["rules"][0]["defaultConfiguration"] == {"level": "error"}
    results = run["results"]
    assert [(x["ruleId"], x["level"]) for x in results] == [("W204", "warning"),
                                                            ("E201", "error")]
    for x in results:
        assert rule_ids[x["ruleIndex"]] == x["ruleId"]
    loc = results[1]["locations"][0]["physicalLocation"]
    assert loc["artifactLocation"]["uri"] == "fz_r_demo.fz"
    assert loc["region"] == {"startLine": 5, "startColumn": 12, "endLine": 5, "endColumn": 14}
    assert results[1]["message"]["text"] == "'e' has no term 'PP' (did you mean 'P'?)"
    related = results[0]["relatedLocations"][0]
    assert related["physicalLocation"]["region"]["startLine"] == 3


def test_sarif_info_level_is_note(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=RULES.replace("R2 if e is Z then", "R2 if e is Z or e is N then"))
    doc = json.loads(run_cli(["check", "--format", "sarif", "."], tmp_path).stdout)
    levels = {x["ruleId"]: x["level"] for x in doc["runs"][0]["results"]}
    assert levels == {"I500": "note"}


def test_github_format(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    r = run_cli(["check", "--format", "github", "."], tmp_path)
    assert r.exit_code == 1
    lines = r.stdout.splitlines()
    assert lines == [
        "::warning file=fz_r_demo.fz,line=4,col=1,endLine=4,endColumn=3,"
        "title=W204 duplicate-rule-name::rule name 'R3' is used twice",
        "::error file=fz_r_demo.fz,line=5,col=12,endLine=5,endColumn=14,"
        "title=E201 undefined-term::'e' has no term 'PP' (did you mean 'P'?)",
    ]
    for line in lines:
        assert re.fullmatch(r"::(error|warning|notice) file=[^,]+,line=\d+,col=\d+,.*::.+", line)


def test_exit_codes_warnings_and_strict(tmp_path: Path) -> None:
    write_demo(tmp_path, inputs=WARN_INPUTS)
    r = run_cli(["check", "."], tmp_path)
    assert r.exit_code == 0
    assert "W401" in r.stdout
    assert r.stderr.strip() == "1 controller checked: 0 errors, 2 warnings"
    assert run_cli(["check", "--strict", "."], tmp_path).exit_code == 1


def test_strict_ignores_info(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=RULES.replace("R2 if e is Z then", "R2 if e is Z or e is N then"))
    r = run_cli(["check", "--strict", "."], tmp_path)
    assert "I500" in r.stdout
    assert r.exit_code == 0


def test_exit_code_2_usage_and_io(tmp_path: Path) -> None:
    r = run_cli(["check"], tmp_path)
    assert r.exit_code == 2
    assert "no path given" in r.stderr
    assert "Traceback" not in r.output
    assert run_cli(["check", "--format", "xml", "."], tmp_path).exit_code == 2
    r = run_cli(["check", "missing.fz"], tmp_path)
    assert r.exit_code == 2
    assert r.stdout == "missing.fz:1:1: E001 error: no such file or directory\n"


def test_io_error_beats_other_errors(tmp_path: Path) -> None:
    write_demo(tmp_path / "a", rules=BAD_RULES)
    r = run_cli(["check", "a", "missing.fz"], tmp_path)
    assert {"E201", "E001"} <= set(re.findall(r" ([EWI]\d{3}) ", r.stdout))
    assert r.exit_code == 2


def _codes(stdout: str) -> list[str]:
    return re.findall(r"^\S+:\d+:\d+: ([EWI]\d{3}) ", stdout, flags=re.M)


def test_select_and_ignore_by_prefix(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES.replace("R1 if e is N", "R1 if e is N or e is Z"))
    assert _codes(run_cli(["check", "."], tmp_path).stdout) == ["I500", "W204", "E201"]
    r = run_cli(["check", "--select", "W2,I500", "."], tmp_path)
    assert _codes(r.stdout) == ["I500", "W204"]
    assert r.exit_code == 0  # the error was not selected
    assert _codes(run_cli(["check", "--select", "E,W204", "."], tmp_path).stdout) == [
        "W204", "E201"]
    assert _codes(run_cli(["check", "--ignore", "W2,I5", "."], tmp_path).stdout) == ["E201"]
    assert _codes(run_cli(["check", "--select", "E2,W", "--ignore", "E201", "."],
                          tmp_path).stdout) == ["W204"]
    # model checks are filtered the same way
    write_demo(tmp_path, inputs=WARN_INPUTS)
    assert _codes(run_cli(["check", "."], tmp_path).stdout) == ["W401", "W405"]
    assert _codes(run_cli(["check", "--ignore", "W405", "."], tmp_path).stdout) == ["W401"]


def test_io_errors_are_never_filtered(tmp_path: Path) -> None:
    r = run_cli(["check", "--select", "W", "missing.fz"], tmp_path)
    assert _codes(r.stdout) == ["E001"]
    assert r.exit_code == 2


def test_pyproject_defaults(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    (tmp_path / "pyproject.toml").write_text(
        '[tool.hexafz]\nignore = ["E2"]\nstrict = true\nformat = "github"\n')
    r = run_cli(["check", "."], tmp_path)
    assert r.stdout.startswith("::warning ")
    assert "E201" not in r.stdout and "W204" in r.stdout
    assert r.exit_code == 1  # strict from the file: warnings fail
    # the command line wins over the file
    r = run_cli(["check", "--format", "text", "--ignore", "W", "."], tmp_path)
    assert _codes(r.stdout) == ["E201"]
    # a comma-separated string is accepted too
    (tmp_path / "pyproject.toml").write_text('[tool.hexafz]\nselect = "W401, E"\n')
    assert _codes(run_cli(["check", "."], tmp_path).stdout) == ["E201"]


def test_pyproject_found_from_a_subdirectory(tmp_path: Path) -> None:
    write_demo(tmp_path / "sub", inputs=WARN_INPUTS)
    (tmp_path / "pyproject.toml").write_text("[tool.hexafz]\nstrict = true\n")
    assert run_cli(["check", "."], tmp_path / "sub").exit_code == 1


def test_suppression_on_the_line(tmp_path: Path) -> None:
    inputs = INPUTS + "e Q -0.5 0 0 0.5  # hexafz: ignore[W401]\n"
    write_demo(tmp_path, inputs=inputs)
    codes = _codes(run_cli(["check", "."], tmp_path).stdout)
    assert "W401" not in codes
    assert "W405" in codes  # only the named code on that line is silenced


def test_suppression_for_the_file(tmp_path: Path) -> None:
    rules = "# hexafz: ignore-file[W405]\n" + RULES
    write_demo(tmp_path, inputs=WARN_INPUTS, rules=rules)
    codes = _codes(run_cli(["check", "."], tmp_path).stdout)
    assert "W405" not in codes
    assert "W401" in codes


def test_suppression_without_codes_is_an_error(tmp_path: Path) -> None:
    write_demo(tmp_path, inputs=INPUTS + "e Q -0.5 0 0 0.5  # hexafz: ignore\n")
    r = run_cli(["check", "."], tmp_path)
    assert "fz_i_demo.fz:4:19: E007 error: a suppression must name the codes it silences" in r.stdout
    assert "W401" in _codes(r.stdout)  # and it silences nothing
    assert r.exit_code == 1


def test_suppression_with_unknown_code(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=RULES + "# hexafz: ignore-file[W999]\n")
    r = run_cli(["check", "."], tmp_path)
    assert "E007 error: unknown code in suppression: W999" in r.stdout


def test_explicit_inputs_and_outputs(tmp_path: Path) -> None:
    (tmp_path / "in.fz").write_text(INPUTS)
    (tmp_path / "out.fz").write_text(OUTPUTS)
    (tmp_path / "rules.fz").write_text(RULES.replace("R3 if e is P", "R3 if e is PP"))
    r = run_cli(["check", "--inputs", "in.fz", "--outputs", "out.fz", "rules.fz"], tmp_path)
    assert r.stdout.startswith("rules.fz:3:12: E201 error: 'e' has no term 'PP'")
    assert r.exit_code == 1
    r = run_cli(["check", "--inputs", "nowhere.fz", "--outputs", "out.fz", "rules.fz"], tmp_path)
    assert r.stdout.startswith("nowhere.fz:1:1: E005 error: no such file")
    assert r.exit_code == 2


def test_directory_with_several_controllers(tmp_path: Path) -> None:
    write_demo(tmp_path, "alpha")
    write_demo(tmp_path, "beta", rules=BAD_RULES)
    (tmp_path / "gamma.fz").write_text(SINGLE)
    r = run_cli(["check", "."], tmp_path)
    assert r.stderr.strip() == "3 controllers checked: 1 error, 1 warning"
    files = {line.split(":")[0] for line in r.stdout.splitlines() if re.match(r"\S+:\d+:", line)}
    assert files == {"fz_r_beta.fz"}
    assert r.exit_code == 1


def test_a_file_of_the_layout_names_its_controller(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    for name in ("fz_i_demo.fz", "fz_o_demo.fz", "fz_r_demo.fz"):
        assert _codes(run_cli(["check", name], tmp_path).stdout) == ["W204", "E201"]


def test_orphan_input_file(tmp_path: Path) -> None:
    (tmp_path / "fz_i_lost.fz").write_text(INPUTS)
    r = run_cli(["check", "."], tmp_path)
    assert r.stdout == "fz_i_lost.fz:1:1: E005 error: no rule file fz_r_lost.fz beside this file\n"
    assert r.exit_code == 2


def test_single_file_controller(tmp_path: Path) -> None:
    (tmp_path / "one.fz").write_text(SINGLE)
    r = run_cli(["check", "one.fz"], tmp_path)
    assert r.stdout == ""
    assert r.exit_code == 0
    bad = SINGLE.replace("[rules]\n", "[rules]\ne X -1 0 0 1\n").replace("[outputs]", "[output]")
    (tmp_path / "one.fz").write_text(bad)
    r = run_cli(["check", "one.fz"], tmp_path)
    assert "one.fz:6:2: E102 error: unknown section [output]" in r.stdout
    assert "hint: did you mean 'outputs'?" in r.stdout
    assert "one.fz:11:1: E102 error: a membership function among the rules" in r.stdout
    # the lines under the unknown section get no second E102 of their own
    assert _codes(r.stdout).count("E102") == 2


def test_single_file_without_sections(tmp_path: Path) -> None:
    (tmp_path / "flat.fz").write_text(INPUTS)
    r = run_cli(["check", "flat.fz"], tmp_path)
    assert "flat.fz:1:1: E102 error: a single-file controller needs [inputs], [outputs] and " \
           "[rules] sections" in r.stdout
    assert r.exit_code == 1


def test_output_file_option(tmp_path: Path) -> None:
    write_demo(tmp_path, rules=BAD_RULES)
    r = run_cli(["check", "--format", "json", "-o", "report.json", "."], tmp_path)
    assert r.stdout == ""
    assert len(json.loads((tmp_path / "report.json").read_text())["diagnostics"]) == 2
    assert r.exit_code == 1


def test_list_codes_documents_every_code() -> None:
    from hexafz.diagnostics import CODES

    r = run_cli(["check", "--list-codes"], Path.cwd())
    assert r.exit_code == 0
    listed = re.findall(r"^([EWI]\d{3}) ", r.stdout, flags=re.M)
    assert listed == list(CODES)


def test_portability_notes_are_opt_in(tmp_path: Path) -> None:
    """I503/I504 (what the original C++ loader could not read) appear only when selected."""
    (tmp_path / "one.fz").write_text(SINGLE.replace("R3 if", "R3  if\t"))
    assert _codes(run_cli(["check", "one.fz"], tmp_path).stdout) == []
    r = run_cli(["check", "--select", "I5", "one.fz"], tmp_path)
    assert _codes(r.stdout) == ["I504", "I503"]
    assert r.stdout.startswith("one.fz:1:1: I504 info: the declaration 'defuzzifier:'")
    assert "one.fz:13:7: I503 info: a tab" in r.stdout
    assert r.exit_code == 0


BAD_CONFIGS = [
    ('[tool.hexafz]\nstrict = "false"\n', "strict: expected true or false"),
    ('[tool.hexafz]\nformat = "xml"\n', "format: 'xml' is not one of"),
    ("[tool.hexafz]\nselect = 5\n", "select: expected code prefixes"),
    ('[tool.hexafz]\nselect = ["ZZZ"]\n', "'ZZZ' is the start of no diagnostic code"),
    ("[tool.hexafz]\nstrictness = true\n", "strictness: unknown key (did you mean 'strict'?)"),
    ("[tool.hexafz\nstrict = true\n", "not valid TOML"),
]


@pytest.mark.parametrize(("text", "fragment"), BAD_CONFIGS)
def test_a_mistake_in_the_pyproject_section_is_exit_2(tmp_path: Path, text: str,
                                                      fragment: str) -> None:
    # a CI gate must not be switched on or off by a typo without a word
    write_demo(tmp_path)
    (tmp_path / "pyproject.toml").write_text(text)
    r = run_cli(["check", "."], tmp_path)
    assert r.exit_code == 2
    assert fragment in r.stderr and "pyproject.toml" in r.stderr


def test_an_unknown_select_prefix_is_exit_2(tmp_path: Path) -> None:
    write_demo(tmp_path)
    r = run_cli(["check", "--select", "W9", "."], tmp_path)
    assert r.exit_code == 2 and "'W9' is the start of no diagnostic code" in r.stderr


def test_three_files_of_one_controller_count_once(tmp_path: Path) -> None:
    write_demo(tmp_path)
    files = sorted(p.name for p in tmp_path.glob("*.fz"))
    assert len(files) == 3
    r = run_cli(["check", *files], tmp_path)
    assert r.exit_code == 0 and "1 controller checked" in r.stderr
