within WheelGround.Interfaces;
connector RealOutput = output Real "Real output signal (as Modelica.Blocks.Interfaces.RealOutput)"
  annotation (
    defaultComponentName = "y",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Polygon(points = {{-100, 100}, {100, 0}, {-100, -100}, {-100, 100}}, lineColor = {0, 0, 127},
        fillColor = {255, 255, 255}, fillPattern = FillPattern.Solid)}),
    Documentation(info = "<html><p>A signal that a component provides: an open blue triangle pointing out of the component, as in the Modelica Standard Library.</p></html>"));
