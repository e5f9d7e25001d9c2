within WheelGround.Interfaces;
connector Frame_a "First frame of a component (filled icon)"
  extends Frame;
  annotation (
    defaultComponentName = "frame_a",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-40, 100}, {40, -100}}, lineColor = {95, 95, 95}, fillColor = {95, 95, 95},
        fillPattern = FillPattern.Solid, lineThickness = 0.5)}),
    Documentation(info = "<html><p>Identical to <a href=\"modelica://WheelGround.Interfaces.Frame\">Frame</a>; the name and the filled icon mark the first side of a two-frame component.</p></html>"));
end Frame_a;
