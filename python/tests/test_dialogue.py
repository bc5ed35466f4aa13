"""`NeedsClarification.answer`: the question `interpret` asks back takes an answer (an option's
number or words) and gives the next interpretation — a goal, or another question — read by the
offline parser through obtea-intent's `continue_with_answer`, the CLI's dialogue."""

import pickle

import pytest

import obtea_rs


def ask(scenario, instruction):
    with pytest.raises(obtea_rs.NeedsClarification) as info:
        obtea_rs.interpret(scenario, instruction, interpreter="parser")
    return info.value


def test_an_ambiguous_mention_is_answered_by_number_or_by_words(cafe):
    e = ask(cafe, "Bring a coffee to the table.")
    assert e.reason == "ambiguous"
    assert e.instruction == "Bring a coffee to the table."
    k = e.options.index("Table2") + 1
    it = e.answer(str(k))
    assert isinstance(it, obtea_rs.Interpretation)
    assert str(it.goal) == "On(Coffee,Table2)"
    assert it.source == "parser" and it.rounds == 0 and it.transcript == []
    assert "table 2" in it.instruction.lower()
    # The goal is planning-ready, like any interpretation's.
    assert obtea_rs.plan(cafe, it.goal).cost > 0
    # The same question answered with words.
    assert str(e.answer("table 1").goal) == "On(Coffee,Table1)"


def test_a_place_left_out_is_added_by_the_answer(cafe):
    e = ask(cafe, "Bring a coffee.")
    assert e.reason == "missing_argument"
    k = e.options.index("Bar") + 1
    it = e.answer(str(k))
    assert str(it.goal) == "On(Coffee,Bar)"
    assert it.instruction.lower().endswith("bar")


def test_an_unknown_object_answered_with_another_unknown_word_asks_again(cafe):
    e = ask(cafe, "bring a pizza to table 2")
    assert e.reason == "unknown_object"
    with pytest.raises(obtea_rs.NeedsClarification) as again:
        e.answer("burger")
    second = again.value
    assert "burger" in second.question
    assert second.instruction == "bring a burger to table 2"
    # The second question continues from the rewritten instruction.
    first = second.options[0]
    assert str(second.answer("1").goal) == f"On({first},Table2)"


def test_an_answer_that_cannot_be_used_is_a_value_error_and_the_question_stays(cafe):
    e = ask(cafe, "Bring a coffee to the table.")
    with pytest.raises(ValueError, match="empty"):
        e.answer("   ")
    with pytest.raises(ValueError, match=f"no option {len(e.options) + 1}"):
        e.answer(str(len(e.options) + 1))
    assert str(e.answer("1").goal).startswith("On(Coffee,")


def test_the_question_pickles_with_what_its_answer_needs(cafe):
    e = ask(cafe, "Bring a coffee to the table.")
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is obtea_rs.NeedsClarification
    assert (back.question, back.options, back.reason, back.instruction) == (
        e.question, e.options, e.reason, e.instruction)
    k = back.options.index("Table3") + 1
    assert str(back.answer(str(k)).goal) == "On(Coffee,Table3)"
