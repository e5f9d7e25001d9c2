within WheelGround.Icons;
partial package TypesPackage "Icon for packages of types"
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = false, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(lineColor = {200, 200, 200}, fillColor = {248, 248, 248}, fillPattern = FillPattern.HorizontalCylinder, extent = {{-100, -100}, {100, 100}}, radius = 25.0),
      Rectangle(lineColor = {128, 128, 128}, extent = {{-100, -100}, {100, 100}}, radius = 25.0),
      Polygon(origin = {-12, -4}, fillColor = {128, 128, 128}, pattern = LinePattern.None, fillPattern = FillPattern.Solid, points = {{-12, 40}, {48, 40}, {48, 26}, {26, 26}, {26, -46}, {10, -46}, {10, 26}, {-12, 26}})}),
    Documentation(info = "<html><p>Icon of a package of types (as Modelica.Icons.TypesPackage).</p></html>"));
end TypesPackage;
