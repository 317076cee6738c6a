"""PNML export (ISO/IEC 15909-2 P/T net) and the reader back to a skeleton net."""
from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET

import pytest

from ext_nets import fixture, flat
from petri.errors import LoadError
from petri.loader import load
from petri.pnml import PNML_NS, PTNET_TYPE, from_pnml, to_pnml, write_pnml

NS = {"pnml": PNML_NS}
NCNAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_.\-]*$")


@pytest.fixture
def cascade_xml():
    return ET.fromstring(to_pnml(load(fixture("cascade"))))


def test_the_root_is_pnml_in_the_2009_grammar_namespace(cascade_xml):
    assert cascade_xml.tag == f"{{{PNML_NS}}}pnml"


def test_there_is_one_ptnet_net_with_one_page(cascade_xml):
    nets = cascade_xml.findall("pnml:net", NS)
    assert len(nets) == 1
    assert nets[0].get("type") == PTNET_TYPE
    assert len(nets[0].findall("pnml:page", NS)) == 1


def test_the_page_holds_every_place_transition_and_arc_of_the_flat_net(cascade_xml):
    net = flat("cascade")
    page = cascade_xml.find("pnml:net/pnml:page", NS)
    arcs = sum(len(t.inputs) + len(t.outputs) for t in net.transitions)
    assert len(page.findall("pnml:place", NS)) == len(net.places) == 5
    assert len(page.findall("pnml:transition", NS)) == len(net.transitions) == 4
    assert len(page.findall("pnml:arc", NS)) == arcs == 8


def test_ids_are_unique_ncnames_and_sub_net_paths_use_dots(cascade_xml):
    ids = [e.get("id") for e in cascade_xml.iter() if e.get("id") is not None]
    assert all(NCNAME.match(i) for i in ids), ids
    assert len(ids) == len(set(ids))
    assert "t_ext_cascade.pick.to_A" in ids


def test_arcs_join_existing_nodes(cascade_xml):
    page = cascade_xml.find("pnml:net/pnml:page", NS)
    nodes = {e.get("id") for e in page if e.tag != f"{{{PNML_NS}}}arc"}
    for arc in page.findall("pnml:arc", NS):
        assert arc.get("source") in nodes and arc.get("target") in nodes


def test_initial_markings_and_arc_weights_are_text_labels():
    xml = ET.fromstring(to_pnml(flat("grow")))
    page = xml.find("pnml:net/pnml:page", NS)
    clock = next(p for p in page.findall("pnml:place", NS)
                 if p.findtext("pnml:name/pnml:text", namespaces=NS) == "clock")
    assert clock.findtext("pnml:initialMarking/pnml:text", namespaces=NS) == "1"
    weights = {a.findtext("pnml:inscription/pnml:text", namespaces=NS)
               for a in page.findall("pnml:arc", NS)}
    assert weights == {"1"}


def test_guards_priorities_and_stages_are_kept_in_toolspecific(cascade_xml):
    page = cascade_xml.find("pnml:net/pnml:page", NS)
    gate = page.find("pnml:transition[@id='t_ext_cascade.gate']", NS)
    tool = gate.find("pnml:toolspecific", NS)
    assert tool.get("tool") == "dsmt-grasp" and tool.get("version")
    assert tool.findtext("pnml:guard", namespaces=NS) == "u >= hold - eps"
    assert tool.findtext("pnml:stage", namespaces=NS) == "gate"
    go_on = page.find("pnml:transition[@id='t_ext_cascade.go_on']", NS)
    assert go_on.findtext("pnml:toolspecific/pnml:priority", namespaces=NS) == "1"


def test_a_round_trip_keeps_places_markings_arcs_and_weights():
    original = flat("cascade")
    back = from_pnml(to_pnml(original))
    assert back.name == original.name
    assert dict(back.places) == dict(original.places)
    assert back.initial_marking == original.initial_marking
    assert [(t.path, dict(t.inputs), dict(t.outputs), t.priority, t.stage)
            for t in back.transitions] == [
        (t.path, dict(t.inputs), dict(t.outputs), t.priority, t.stage)
        for t in original.transitions]
    assert dict(back.params) == dict(original.params)
    assert dict(back.data) == dict(original.data)


def test_weights_above_one_survive_the_round_trip():
    from petri.model import FlatNet, FlatTransition, Place

    net = FlatNet("w", {"a": Place("a", 3), "b": Place("b")},
                  (FlatTransition("w/t", {"a": 3}, {"b": 2}, None),), {}, {})
    back = from_pnml(to_pnml(net))
    assert dict(back.transitions[0].inputs) == {"a": 3}
    assert dict(back.transitions[0].outputs) == {"b": 2}


def test_write_pnml_replaces_the_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "net.pnml"
    target.write_text("old")
    write_pnml(load(fixture("cascade")), target)
    assert ET.parse(target).getroot().tag == f"{{{PNML_NS}}}pnml"
    assert [p.name for p in tmp_path.iterdir()] == ["net.pnml"]


def test_write_pnml_follows_a_symlink_and_keeps_the_file_mode(tmp_path):
    real = tmp_path / "real.pnml"
    real.write_text("old")
    real.chmod(0o640)
    link = tmp_path / "link.pnml"
    link.symlink_to(real)
    write_pnml(load(fixture("cascade")), link)
    assert link.is_symlink() and ET.parse(real).getroot().tag == f"{{{PNML_NS}}}pnml"
    assert real.stat().st_mode & 0o777 == 0o640
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.pnml", "real.pnml"]


def test_write_pnml_writes_into_a_device_instead_of_replacing_it():
    assert write_pnml(load(fixture("cascade")), "/dev/null").name == "null"
    assert os.path.exists("/dev/null") and not os.path.isfile("/dev/null")


def test_reading_something_that_is_not_pnml_is_a_load_error():
    with pytest.raises(LoadError, match="not a PNML document"):
        from_pnml("<html/>")
    with pytest.raises(LoadError, match="not XML"):
        from_pnml("<pnml")
