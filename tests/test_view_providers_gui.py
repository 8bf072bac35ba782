"""Features made in the GUI show their icon and own their sketches in the tree, across save/reopen."""
from gui_runner import run_gui


def test_section_feature_claims_its_sketches_and_deletes_them(tmp_path):
    path = str(tmp_path / "owned.FCStd")
    result = run_gui('''
        import freecad_cagd.app as cagd
        doc = FreeCAD.newDocument("Owned")
        die = cagd.make_sample("die", doc)
        sec = cagd.make_section(die, normal=(1, 0, 0), offsets=[-300, -200], doc=doc)
        proxy = sec.ViewObject.Proxy
        result["children"] = sorted(o.Name for o in proxy.claimChildren())
        result["sketches"] = sorted(sec.SketchNames)
        result["icon"] = proxy.getIcon()
        doc.saveAs(%r)
        FreeCAD.closeDocument(doc.Name)
        doc = FreeCAD.openDocument(%r)
        sec = doc.getObject("CAGDSection")
        result["children_reopened"] = sorted(o.Name for o in sec.ViewObject.Proxy.claimChildren())
        sec.ViewObject.Proxy.onDelete(sec.ViewObject, [])
        doc.removeObject(sec.Name)
        result["left"] = sorted(o.Name for o in doc.Objects)
    ''' % (path, path))
    assert "error" not in result, result.get("error")
    assert len(result["sketches"]) == 2
    assert result["children"] == result["sketches"]
    assert result["children_reopened"] == result["sketches"]
    assert result["icon"].endswith("CAGD_Section.svg")
    assert result["left"] == ["Sample_die"]
