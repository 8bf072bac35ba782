<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>CAGD Sections &amp; Offsets</name>
  <description>Plane sections and d-offsets of B-spline faces by algebraic methods (implicitization, exact topology of plane algebraic curves), written back as parametric Sketcher sketches.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="dev@cagd.local">CAGD Sections &amp; Offsets developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>resources/icons/CAGD_Workbench.svg</icon>
  <depend type="python">numpy</depend>
  <depend type="python">sympy</depend>
  <depend type="python">python-flint</depend>
  <content>
    <workbench>
      <name>CAGD</name>
      <classname>CAGDWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/CAGD_Workbench.svg</icon>
      <freecadmin>0.20</freecadmin>
    </workbench>
  </content>
</package>
