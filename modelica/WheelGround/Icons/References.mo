within WheelGround.Icons;
partial class References "Icon for a list of references"
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = false, extent = {{-100, -100}, {100, 100}}), graphics = {
      Polygon(points = {{-100, -80}, {-100, 60}, {-80, 54}, {-80, -92}, {-100, -80}}, lineColor = {0, 0, 0}, fillColor = {245, 245, 245}, fillPattern = FillPattern.Solid),
      Polygon(points = {{-80, -92}, {-80, 54}, {80, 54}, {80, -92}, {-80, -92}}, lineColor = {0, 0, 0}, fillColor = {245, 245, 245}, fillPattern = FillPattern.Solid),
      Line(points = {{-60, 30}, {60, 30}}), Line(points = {{-60, 0}, {60, 0}}), Line(points = {{-60, -30}, {60, -30}}), Line(points = {{-60, -60}, {20, -60}})}),
    Documentation(info = "<html><p>Icon of a list of references (as Modelica.Icons.References).</p></html>"));
end References;
