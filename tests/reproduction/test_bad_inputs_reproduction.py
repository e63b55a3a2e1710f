"""Bad inputs of the reproduction stage: each raises a cpnet_lab error naming the file, field or value."""


import pytest

from cpnet_lab.errors import DataFileError, InputError, PlanningError
from cpnet_lab.synthetic import simulate
from cpnet_lab.reproduction import (check_reproduction, load_data, recorded_trajectories, reproduce_paper,
                                    reproduction_window, search_dataset, Subject)
from cpnet_lab.reproduction.dataset import database
from cpnet_lab.reproduction.sources import read_judgments, read_scores
from cpnet_lab.validation.robustness import robustness_study




@pytest.mark.parametrize("call, error, fragment", [
    (lambda: reproduce_paper("0.3"), InputError, "alpha1 must be a number in .* got the str '0.3'"),
    (lambda: reproduce_paper(0.2, True), InputError, "alpha2 must be a number in .* got the bool True"),
    (lambda: reproduce_paper(source="web"), InputError, "source must be one of .* got 'web'"),
    (lambda: reproduce_paper(source="dataset", kind="scores"), InputError, "kind must be one of .* 'scores'"),
    (lambda: load_data(source=None), InputError, "source must be one of .* got None"),
    (lambda: recorded_trajectories("dataset"), PlanningError, "source must be one of .* got 'dataset'"),
    (lambda: recorded_trajectories("raw", seed="7"), PlanningError, "seed must be an integer, got '7'"),
    (lambda: check_reproduction("000001111", 0.2, 0.7), InputError, "got str '000001111'"),
    (lambda: reproduction_window(database(), strict=False), InputError, "strict=True"),
    (lambda: database("scores"), InputError, "kind must be one of .* 'scores'"),
    (lambda: Subject("15"), InputError, "Subject scale .* got '15'"),
    (lambda: Subject(15.0).log_likelihood([1.0, "a"], [(0, 1)]), InputError, "must be a 1-D numeric"),
    (lambda: search_dataset(iterations=-3), InputError, "iterations must be an integer >= 0, got -3"),
    (lambda: search_dataset(draws="10", recordings=False), InputError, "draws must be an integer >= 0, got '10'"),
    (lambda: robustness_study(n_subjects=2.5), InputError, "n_subjects must be an integer .* got 2.5"),
    (lambda: simulate.simulate_reach("000001111", min_margin=-0.001), InputError, "min_margin .* got -0.001"),
    (lambda: simulate.simulate_reach("000001111", accept_options="mean"), InputError, "accept_options .* 'mean'"),
])
def test_bad_arguments(call, error, fragment):
    with pytest.raises(error, match=fragment):
        call()


@pytest.mark.parametrize("call, fragment", [
    (lambda: search_dataset(iterations=10 ** 9, recordings=False), "iterations=1000000000 exceeds the budget"),
    (lambda: search_dataset(refine_iterations=10 ** 7, recordings=False), "refine_iterations=10000000 exceeds"),
    (lambda: robustness_study(n_subjects=10 ** 6), "n_subjects must be an integer in \\[1, 20000\\]"),
])
def test_combinatorial_calls_have_a_budget(time_limit, call, fragment):
    with pytest.raises(InputError, match=fragment):
        call()


SCORES_HEADER = "file,name,score\n"


@pytest.mark.parametrize("text, fragment", [
    ("name,score\nT1,3\n", "expected a header with columns file,name,score"),
    (SCORES_HEADER + "a.json,T1,nan\n", "row 1 score 'nan' is not finite"),
    (SCORES_HEADER + "a.json,T1,-inf\n", "row 1 score '-inf' is not finite"),
    (SCORES_HEADER + "a.json,T1,ten\n", "row 1 score 'ten' is not a number"),
    (SCORES_HEADER + "a.json,T1,\n", "row 1 score '' is not a number"),
    (SCORES_HEADER + "a.json,1T,3\n", "row 1 name '1T' is not a trajectory name"),
    (SCORES_HEADER + "a.json,T 1,3\n", "row 1 name 'T 1' is not a trajectory name"),
    (SCORES_HEADER + "../a.json,T1,3\n", "row 1 file '../a.json' is not a .json file name"),
    (SCORES_HEADER + "a.csv,T1,3\n", "row 1 file 'a.csv' is not a .json file name"),
    (SCORES_HEADER + "a.json,T1,3\nb.json,T1,2\n", "row 2 repeats name 'T1'"),
])
def test_bad_scores_file(tmp_path, text, fragment):
    path = tmp_path / "learn10_scores.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataFileError, match=fragment) as raised:
        read_scores(path)
    assert str(path) in str(raised.value)


@pytest.mark.parametrize("text, fragment", [
    ("winner,loser\nT1,T2\n", "expected a header with columns better,worse"),
    ("better,worse\nT1,T9\n", "row 1 worse 'T9' is not one of the trajectories"),
    ("better,worse\nT1,T1\n", "row 1 compares 'T1' with itself"),
    ("better,worse\nT1,T2\nT2,T1\n", "row 2 judges the pair T2, T1 a second time"),
])
def test_bad_judgments_file(tmp_path, text, fragment):
    path = tmp_path / "learn10_judgments.csv"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(DataFileError, match=fragment) as raised:
        read_judgments(path, ["T1", "T2", "T3"])
    assert str(path) in str(raised.value)


def test_missing_scores_file_is_named(tmp_path):
    with pytest.raises(DataFileError, match="learn10_scores.csv: scores file not found"):
        load_data("raw", tmp_path)
