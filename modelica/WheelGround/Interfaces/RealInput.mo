within WheelGround.Interfaces;
connector RealInput = input Real "Real input signal (as Modelica.Blocks.Interfaces.RealInput)"
  annotation (
    defaultComponentName = "u",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Polygon(points = {{-100, 100}, {100, 0}, {-100, -100}, {-100, 100}}, lineColor = {0, 0, 127},
        fillColor = {0, 0, 127}, fillPattern = FillPattern.Solid)}),
    Documentation(info = "<html><p>A signal that a component reads: a filled blue triangle pointing into the component, as in the Modelica Standard Library. Give it a unit with a modifier, e.g. <code>RealInput tau(final unit = \"N.m\")</code>.</p></html>"));
