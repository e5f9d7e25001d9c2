within WheelGround.Icons;
partial class Information "Icon for general information"
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = false, extent = {{-100, -100}, {100, 100}}), graphics = {
      Ellipse(lineColor = {75, 138, 73}, fillColor = {75, 138, 73}, pattern = LinePattern.None, fillPattern = FillPattern.Solid, extent = {{-100, -100}, {100, 100}}),
      Polygon(origin = {-4, 0}, fillColor = {255, 255, 255}, pattern = LinePattern.None, fillPattern = FillPattern.Solid, points = {{-15, 40}, {15, 40}, {15, -60}, {-15, -60}, {-15, 40}}),
      Ellipse(origin = {-4, 0}, fillColor = {255, 255, 255}, pattern = LinePattern.None, fillPattern = FillPattern.Solid, extent = {{-20, 50}, {20, 90}})}),
    Documentation(info = "<html><p>Icon of a documentation class (as Modelica.Icons.Information).</p></html>"));
end Information;
