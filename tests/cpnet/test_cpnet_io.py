"""cpnet_lab.cpnet.io: JSON and CRISNER XML files, good and bad."""

import json
from pathlib import Path

import pytest

from cpnet_lab.cpnet import CPNet, random_cpnet
from cpnet_lab.errors import CPNetError, DataFileError

DATA = Path(__file__).resolve().parents[1] / "data" / "cpnet"


def test_json_fixture_reads_and_round_trips(tmp_path):
    net = CPNet.read_json(DATA / "dinner.json")
    assert net.name.startswith("My dinner")
    out = net.write_json(tmp_path / "dinner.json")
    assert CPNet.read_json(out) == net
    assert json.loads(out.read_text()) == json.loads((DATA / "dinner.json").read_text())


def test_json_keeps_ints_and_strings_apart(tmp_path):
    net = CPNet({"A": [0, 1], "B": ["0", "1"]}, {"B": ["A"]},
                {"A": [{"if": {}, "prefer": [1, 0]}],
                 "B": [{"if": {"A": 0}, "prefer": ["1", "0"]}, {"if": {"A": 1}, "prefer": ["0", "1"]}]})
    back = CPNet.read_json(net.write_json(tmp_path / "n.json"))
    assert back.domains == {"A": (0, 1), "B": ("0", "1")}
    assert back.to_dict() == net.to_dict()


def test_incomplete_json_round_trip(tmp_path):
    net = CPNet.read_json(DATA / "paper_table2.json")
    back = CPNet.read_json(net.write_json(tmp_path / "t2.json"))
    assert back == net and back.incomplete and back.missing_rows() == net.missing_rows()


def test_write_never_overwrites_by_default(tmp_path):
    net = CPNet.read_json(DATA / "dinner.json")
    target = tmp_path / "net.json"
    target.write_text("precious")
    with pytest.raises(DataFileError, match="exists"):
        net.write_json(target)
    assert target.read_text() == "precious"
    with pytest.raises(DataFileError, match="exists"):
        net.write_xml(target)
    net.write_json(target, overwrite=True)
    assert CPNet.read_json(target) == net
    assert [p.name for p in tmp_path.iterdir()] == ["net.json"]   # no temporary left behind


def test_write_refuses_data_raw(tmp_path, monkeypatch):
    monkeypatch.setenv("CPNET_LAB_DATA", str(tmp_path))
    (tmp_path / "raw").mkdir()
    net = CPNet.read_json(DATA / "dinner.json")
    with pytest.raises(DataFileError, match="immutable"):
        net.write_json(tmp_path / "raw" / "n.json")


@pytest.mark.parametrize("text, match", [
    ("", "empty"),
    ("{\"domains\": ", "malformed JSON at line 1"),
    ("[1, 2]", "JSON object"),
    ("{\"domains\": {\"A\": []}, \"parents\": {}, \"cpt\": {}}", "empty"),
])
def test_bad_json_files(tmp_path, text, match):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(DataFileError, match=match) as info:
        CPNet.read_json(path)
    assert str(info.value).startswith(str(path))


def test_missing_file():
    with pytest.raises(DataFileError, match="no such file"):
        CPNet.read_json(DATA / "nope.json")


def test_xml_fixtures():
    dress = CPNet.read_xml(DATA / "evening_dress.xml")
    assert dress.variables == ("J", "P", "S")
    assert dress.preference("S", {"J": "black", "P": "white"}) == ("white", "red")
    tern = CPNet.read_xml(DATA / "gencpnet_ternary.xml")
    assert tern.domains == {"x1": (1, 2, 3), "x2": (1, 2)}
    assert tern.preference("x1") == (2, 3, 1)
    assert tern.optimal_outcome() == {"x1": 2, "x2": 2}


def test_xml_round_trip(tmp_path):
    for net in (CPNet.read_xml(DATA / "evening_dress.xml"), CPNet.read_xml(DATA / "gencpnet_ternary.xml"),
                random_cpnet(7, domain_size=3, seed=2)):
        path = net.write_xml(tmp_path / "net.xml", overwrite=True)
        back = CPNet.read_xml(path)
        assert back == net and back.to_dict() == net.to_dict()


def test_xml_incomplete(tmp_path):
    net = CPNet.read_json(DATA / "paper_table2.json")
    path = net.write_xml(tmp_path / "t2.xml")
    with pytest.raises(DataFileError, match="incomplete=True"):
        CPNet.read_xml(path)
    assert CPNet.read_xml(path, incomplete=True) == net


@pytest.mark.parametrize("name, match", [
    ("entity_bomb.xml", "DTD or entities"),
    ("truncated.xml", "malformed or truncated XML at line"),
    ("not_total.xml", "total order"),
])
def test_bad_xml_fixtures(name, match):
    with pytest.raises(DataFileError, match=match) as info:
        CPNet.read_xml(DATA / name)
    assert str(info.value).startswith(str(DATA / name))


def _spec(body):
    return f"<?xml version='1.0'?><PREFERENCE-SPECIFICATION>{body}</PREFERENCE-SPECIFICATION>"


VAR = "<PREFERENCE-VARIABLE><VARIABLE-NAME>a</VARIABLE-NAME><DOMAIN-VALUE>x</DOMAIN-VALUE>" \
      "<DOMAIN-VALUE>y</DOMAIN-VALUE></PREFERENCE-VARIABLE>"


def _st(pref, extra=""):
    return (f"<PREFERENCE-STATEMENT><STATEMENT-ID>s</STATEMENT-ID><PREFERENCE-VARIABLE>a"
            f"</PREFERENCE-VARIABLE>{extra}<PREFERENCE>{pref}</PREFERENCE></PREFERENCE-STATEMENT>")


@pytest.mark.parametrize("text, match", [
    ("<ROOT/>", "root element must be PREFERENCE-SPECIFICATION"),
    (_spec(""), "no PREFERENCE-VARIABLE"),
    (_spec("<PREFERENCE-VARIABLE><VARIABLE-NAME>a</VARIABLE-NAME></PREFERENCE-VARIABLE>"), "empty domain"),
    (_spec(VAR + _st("x:z")), "not in the domain"),
    (_spec(VAR + _st("x:y:x")), "cycle"),
    (_spec(VAR + _st("x:y", "<CONDITION>b=1</CONDITION>")), "unknown variable 'b'"),
    (_spec(VAR + _st("x:y", "<CONDITION>a</CONDITION>")), "variable=value"),
    (_spec(VAR + _st("x:y", "<REGARDLESS-OF>a</REGARDLESS-OF>")), "only CP-net statements"),
    (_spec(VAR + _st("x:y") + _st("y:x")), "used twice"),
    (_spec(VAR + "<FOO/>"), "unexpected element"),
    (_spec(VAR), "no row"),
])
def test_bad_xml_texts(tmp_path, text, match):
    path = tmp_path / "bad.xml"
    path.write_text(text)
    with pytest.raises(DataFileError, match=match):
        CPNet.read_xml(path)


@pytest.mark.parametrize("domains, match", [
    ({"a": ["1", "2"]}, "integer-looking"),
    ({"a": [1, "b"]}, "mixes ints and strings"),
    ({"a": ["x:y", "z"]}, "cannot be written"),
    ({"a=b": ["x", "z"]}, "cannot be written"),
])
def test_write_xml_refuses_lossy_nets(tmp_path, domains, match):
    (var, values), = domains.items()
    net = CPNet(domains, {}, {var: [{"if": {}, "prefer": values}]})
    with pytest.raises(CPNetError, match=match):
        net.write_xml(tmp_path / "n.xml")
    assert not (tmp_path / "n.xml").exists()


def test_write_xml_refuses_parents_without_rows(tmp_path):
    net = CPNet({"a": [0, 1], "b": [0, 1]}, {"b": ["a"]}, {"a": [{"if": {}, "prefer": [0, 1]}]},
                incomplete=True)
    with pytest.raises(CPNetError, match="parents but no CPT row"):
        net.write_xml(tmp_path / "n.xml")
