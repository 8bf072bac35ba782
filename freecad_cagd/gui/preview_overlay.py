"""A temporary Coin node in the 3D view: the task panels' live preview.

Not a document object, so nothing enters the document or its undo history. The
node is a named ``SoSeparator`` (``NAME``) holding a colour, a line/point style and
one ``SoLineSet``/``SoPointSet`` per polyline; ``clear`` removes it (Cancel, OK,
every new preview).
"""
import FreeCADGui

NAME = "CAGDPreview"
MOST_POINTS = 500  # per polyline drawn
PREVIEW_DELAY_MS = 400  # a change is previewed once the user pauses this long


class Overlay:
    """The preview node of one panel in the active 3D view."""

    def __init__(self):
        self._shown = None

    def show(self, polylines, points, colour, point_colour):
        """Draw ``polylines`` (arrays (k, 3)) and isolated ``points`` ((x, y, z)); replaces the last one."""
        self.clear()
        try:
            from pivy import coin
        except ImportError:
            return
        doc = FreeCADGui.ActiveDocument
        view = doc.ActiveView if doc is not None else None
        if view is None or not hasattr(view, "getSceneGraph"):
            return
        root = coin.SoSeparator()
        root.setName(NAME)
        style = coin.SoDrawStyle()
        style.lineWidth = 3
        style.pointSize = 9
        root.addChild(style)
        lines = coin.SoSeparator()
        lines.addChild(_colour(coin, colour))
        for pts in polylines:
            step = max(1, len(pts) // MOST_POINTS)
            chosen = [list(map(float, p)) for p in pts[::step]] + [list(map(float, pts[-1]))]
            lines.addChild(_coords(coin, chosen))
            lines.addChild(coin.SoLineSet())
        root.addChild(lines)
        if points:
            dots = coin.SoSeparator()
            dots.addChild(_colour(coin, point_colour))
            dots.addChild(_coords(coin, [list(map(float, p)) for p in points]))
            dots.addChild(coin.SoPointSet())
            root.addChild(dots)
        view.getSceneGraph().addChild(root)
        self._shown = (view, root)

    def clear(self):
        """Remove the node (if the view still exists)."""
        if self._shown is not None:
            view, root = self._shown
            self._shown = None
            try:
                view.getSceneGraph().removeChild(root)
            except Exception:  # the view was closed meanwhile
                pass

    @property
    def shown(self):
        return self._shown is not None


def _colour(coin, rgb):
    node = coin.SoBaseColor()
    node.rgb = tuple(rgb)
    return node


def _coords(coin, pts):
    node = coin.SoCoordinate3()
    node.point.setValues(0, len(pts), pts)
    return node


def preview_nodes(view):
    """How many preview nodes the scene graph of ``view`` holds (what tests check)."""
    graph = view.getSceneGraph()
    return sum(1 for k in range(graph.getNumChildren()) if graph.getChild(k).getName() == NAME)
