within WheelGround.Forces;
model LineSpringDamper "Linear spring and damper in parallel, acting along the line between two frame origins"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter WheelGround.Units.SI.TranslationalSpringConstant k "spring constant";
  parameter WheelGround.Units.SI.TranslationalDampingConstant d = 0 "damping constant";
  parameter WheelGround.Units.SI.Length s_0 "unstretched length";
  WheelGround.Units.SI.Length s "distance between the frame origins";
  WheelGround.Units.SI.Velocity v "der(s)";
  WheelGround.Units.SI.Force f "tension: force pulling the frames together";
  WheelGround.Units.SI.Energy E_spring "elastic energy";
  WheelGround.Units.SI.Power P_damper "power dissipated by the damper";
  Real n[2](each unit = "1") "unit vector from frame_a to frame_b";
equation
  s = sqrt((frame_b.x - frame_a.x) ^ 2 + (frame_b.y - frame_a.y) ^ 2);
  n = {frame_b.x - frame_a.x, frame_b.y - frame_a.y} / s;
  v = der(s);
  f = k * (s - s_0) + d * v;
  // frame_b is pulled towards frame_a by the tension f (cut force on this element = -force on the body)
  frame_b.fx = f * n[1];
  frame_b.fy = f * n[2];
  frame_a.fx = -f * n[1];
  frame_a.fy = -f * n[2];
  frame_a.t = 0;
  frame_b.t = 0;
  E_spring = 0.5 * k * (s - s_0) ^ 2;
  P_damper = d * v ^ 2;
  annotation (
    defaultComponentName = "springDamper",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-80, 0}, {-60, 0}, {-60, 40}, {-40, 40}, {-30, 60}, {-10, 20}, {10, 60}, {30, 20}, {40, 40}, {60, 40}, {60, 0}, {80, 0}},
        color = {0, 0, 0}),
      Line(points = {{-60, 0}, {-60, -40}, {-10, -40}}, color = {0, 0, 0}),
      Rectangle(extent = {{-20, -20}, {40, -60}}, lineColor = {0, 0, 0}, fillColor = {192, 192, 192},
        fillPattern = FillPattern.Solid),
      Line(points = {{-10, -25}, {-10, -55}}, color = {0, 0, 0}, thickness = 0.5),
      Line(points = {{40, -40}, {60, -40}, {60, 0}}, color = {0, 0, 0}),
      Text(extent = {{-150, -65}, {150, -95}}, textString = "k=%k", textColor = {0, 0, 0})}),
    Documentation(info = "<html><p>Tension <code>f = k (s - s_0) + d der(s)</code> along the line between the frame origins (negative when compressed). The frames must not coincide. Used for the radial tyre compliance of <a href=\"modelica://WheelGround.Tyres.CornerCrank\">Tyres.CornerCrank</a>.</p></html>"));
end LineSpringDamper;
