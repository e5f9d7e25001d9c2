within WheelGround.Interfaces;
connector Frame_b "Second frame of a component (open icon)"
  extends Frame;
  annotation (
    defaultComponentName = "frame_b",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-40, 100}, {40, -100}}, lineColor = {95, 95, 95}, fillColor = {255, 255, 255},
        fillPattern = FillPattern.Solid, lineThickness = 0.5)}),
    Documentation(info = "<html><p>Identical to <a href=\"modelica://WheelGround.Interfaces.Frame\">Frame</a>; the name and the open icon mark the second side of a two-frame component.</p></html>"));
end Frame_b;
