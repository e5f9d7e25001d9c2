within WheelGround.Icons;
partial class ReleaseNotes "Icon for release notes"
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = false, extent = {{-100, -100}, {100, 100}}), graphics = {
      Polygon(points = {{-80, -100}, {-80, 100}, {0, 100}, {0, 20}, {80, 20}, {80, -100}, {-80, -100}}, lineColor = {0, 0, 0}, fillColor = {245, 245, 245}, fillPattern = FillPattern.Solid),
      Polygon(points = {{0, 100}, {80, 20}, {0, 20}, {0, 100}}, lineColor = {0, 0, 0}, fillColor = {215, 215, 215}, fillPattern = FillPattern.Solid),
      Line(points = {{2, -12}, {50, -12}}), Line(points = {{2, -40}, {50, -40}}), Line(points = {{2, -68}, {50, -68}}),
      Ellipse(extent = {{-56, 2}, {-28, -26}}, fillColor = {215, 215, 215}, fillPattern = FillPattern.Solid, lineColor = {0, 0, 0}),
      Ellipse(extent = {{-56, -26}, {-28, -54}}, fillColor = {215, 215, 215}, fillPattern = FillPattern.Solid, lineColor = {0, 0, 0}),
      Ellipse(extent = {{-56, -54}, {-28, -82}}, fillColor = {215, 215, 215}, fillPattern = FillPattern.Solid, lineColor = {0, 0, 0})}),
    Documentation(info = "<html><p>Icon of release notes (as Modelica.Icons.ReleaseNotes).</p></html>"));
end ReleaseNotes;
