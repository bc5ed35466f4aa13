"""Bad inputs raise the right exception types, with the CLI's messages and locations."""

import pytest

import obtea_rs


def test_syntax_error_has_a_column(cafe):
    with pytest.raises(obtea_rs.GoalSyntaxError) as e:
        obtea_rs.parse_goal("On(Coffee, Table1) & (Holding(Nothing)", cafe)
    err = e.value
    assert isinstance(err, obtea_rs.GoalError) and isinstance(err, obtea_rs.ObteaError)
    assert err.column == 39 and err.offset == 38
    assert err.issues[0].kind == "syntax"
    msg = str(err)
    assert msg.startswith("invalid goal formula (goal)")
    assert "goal:1:39: syntax error: expected" in msg
    assert msg.splitlines()[-1] == "    " + " " * 38 + "^"


def test_syntax_errors_without_a_scenario():
    with pytest.raises(obtea_rs.GoalSyntaxError) as e:
        obtea_rs.parse_goal("On_Coffee_Table1 &")
    assert e.value.column == 19


def test_unknown_names_are_semantic_errors_with_suggestions(cafe):
    with pytest.raises(obtea_rs.GoalSemanticError) as e:
        obtea_rs.plan(cafe, "On(Coffee,Table1) & On(Cofee,Tabel2)")
    err = e.value
    assert err.column == 24  # points at `Cofee`
    kinds = [i.kind for i in err.issues]
    assert kinds == ["unknown_object", "unknown_object"]
    assert [i.suggestion for i in err.issues] == ["Coffee", "Table2"]
    assert "goal:1:24: unknown object `Cofee`" in str(err)
    with pytest.raises(obtea_rs.GoalSemanticError) as e:
        obtea_rs.parse_goal("Holds(Coffee)", cafe)
    assert e.value.issues[0].kind == "unknown_predicate"
    with pytest.raises(obtea_rs.GoalSemanticError) as e:
        obtea_rs.parse_goal("On(Coffee)", cafe)
    assert e.value.issues[0].kind == "wrong_arity"


def test_goal_checked_late_against_the_scenario(cafe):
    g = obtea_rs.parse_goal("On_Coffee_Nowhere")  # fine without a scenario
    assert g.scenario is None and g.dnf() == [["On(Coffee,Nowhere)"]]
    with pytest.raises(obtea_rs.GoalSemanticError):
        obtea_rs.plan(cafe, g)


def test_contradictions_are_goal_errors(cafe):
    with pytest.raises(obtea_rs.GoalError) as e:
        obtea_rs.parse_goal("Active(AC) & ~Active(AC)", cafe)
    assert type(e.value) is obtea_rs.GoalError
    assert "contradictory" in str(e.value)


def test_scenario_errors_carry_every_location():
    text = '[scenario]\nname = "t"\n\n[types]\nLamp = ["L1"]\n\n[predicates]\nOn = ["Lampp"]\n'
    with pytest.raises(obtea_rs.ScenarioError) as e:
        obtea_rs.Scenario.from_toml(text, name="bad.toml")
    err = e.value
    assert err.diagnostics, str(err)
    d = err.diagnostics[0]
    assert d.file == "bad.toml" and d.line == 8
    assert str(err).startswith(f"bad.toml:8:{d.column}: ")
    assert d.location == f"bad.toml:8:{d.column}"
    assert err.path is None


def test_toml_syntax_error_location():
    with pytest.raises(obtea_rs.ScenarioError) as e:
        obtea_rs.Scenario.from_toml("[scenario]\nname = 1\n", name="x.toml")
    assert e.value.diagnostics[0].location == "x.toml:2:8" or e.value.diagnostics[0].line == 2


def test_missing_file(tmp_path):
    p = tmp_path / "missing.toml"
    with pytest.raises(obtea_rs.ScenarioError) as e:
        obtea_rs.Scenario.from_file(p)
    assert str(e.value).startswith(f"cannot read {p}: ")
    assert e.value.path == str(p) and e.value.diagnostics == []


def test_bad_states_and_actions(cafe):
    with pytest.raises(ValueError, match="unknown atom `On\\(Cofee,Table1\\)`"):
        obtea_rs.plan(cafe, "On(Coffee,Table1)", start=["On(Cofee,Table1)"])
    with pytest.raises(TypeError):
        cafe.state("On(Coffee,Table1)")
    with pytest.raises(KeyError, match="did you mean"):
        cafe.action("PickUp(Cofee)")
    with pytest.raises(ValueError, match="not applicable"):
        cafe.execute(["PutDown(Coffee,Table1)"])


def test_builder_errors():
    with pytest.raises(obtea_rs.ScenarioError, match="unknown atom `Off\\(L1\\)`"):
        obtea_rs.Scenario.build("s", [("Lamp", ["L1"])], [("On", ["Lamp"])], [("TurnOn(L1)", ["~On(L1)"], ["Off(L1)"], [], 1)])
