"""The current GUI selection in the form the ``make_*`` commands record."""
import FreeCADGui


def selection_links():
    """``[(object name, [face names])]`` of the current selection (faces only, or whole objects)."""
    links = []
    for sel in FreeCADGui.Selection.getSelectionEx():
        obj = sel.Object
        if not hasattr(obj, "Shape"):
            continue
        faces = [n for n in sel.SubElementNames if n.startswith("Face")]
        links.append((obj.Name, faces))
    return links
