within WheelGround.Joints;
model Revolute "Ideal revolute joint (pin)"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter StateSelect stateSelect = StateSelect.default "state selection of phi and w";
  WheelGround.Units.SI.Angle phi(start = 0, stateSelect = stateSelect) "angle of frame_b relative to frame_a";
  WheelGround.Units.SI.AngularVelocity w(start = 0, stateSelect = stateSelect) "der(phi)";
equation
  frame_b.x = frame_a.x;
  frame_b.y = frame_a.y;
  frame_b.phi = frame_a.phi + phi;
  w = der(phi);
  frame_a.fx + frame_b.fx = 0;
  frame_a.fy + frame_b.fy = 0;
  frame_a.t + frame_b.t = 0;
  frame_b.t = 0 "no torque about the free axis";
  annotation (
    defaultComponentName = "revolute",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-100, 30}, {-30, -30}}, lineColor = {64, 64, 64}, fillColor = {192, 192, 192},
        fillPattern = FillPattern.HorizontalCylinder),
      Rectangle(extent = {{30, 30}, {100, -30}}, lineColor = {64, 64, 64}, fillColor = {255, 255, 255},
        fillPattern = FillPattern.HorizontalCylinder),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {64, 64, 64}, fillColor = {255, 255, 255},
        fillPattern = FillPattern.Solid),
      Ellipse(extent = {{-10, 10}, {10, -10}}, lineColor = {64, 64, 64}, fillColor = {64, 64, 64},
        fillPattern = FillPattern.Solid)}),
    Documentation(info = "<html><p>Frames a and b share their origin; frame_b turns freely by <code>phi</code> against frame_a. A drive torque across the joint is a separate element (<a href=\"modelica://WheelGround.Sources\">Sources</a>) connected to the same two frames.</p></html>"));
end Revolute;
