within WheelGround.Icons;
partial package IconsPackage "Icon for the package of icons"
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = false, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(lineColor = {200, 200, 200}, fillColor = {248, 248, 248}, fillPattern = FillPattern.HorizontalCylinder, extent = {{-100, -100}, {100, 100}}, radius = 25.0),
      Rectangle(lineColor = {128, 128, 128}, extent = {{-100, -100}, {100, 100}}, radius = 25.0),
      Polygon(origin = {-8, 14}, lineColor = {64, 64, 64}, fillColor = {192, 192, 192}, fillPattern = FillPattern.Solid, points = {{-15, 93}, {-5, 87}, {5, 93}, {5, -33}, {-15, -33}, {-15, 93}}),
      Ellipse(origin = {-8, 14}, lineColor = {64, 64, 64}, fillColor = {255, 215, 136}, fillPattern = FillPattern.Solid, extent = {{-45, -55}, {35, 25}})}),
    Documentation(info = "<html><p>Icon of the package of icons (as Modelica.Icons.IconsPackage).</p></html>"));
end IconsPackage;
