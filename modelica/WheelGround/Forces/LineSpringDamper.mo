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
  annotation (Documentation(info = "<html><p>Tension <code>f = k (s - s_0) + d der(s)</code> along the line between the frame origins (negative when compressed). The frames must not coincide. Used for the radial tyre compliance of <a href=\"modelica://WheelGround.Tyres.CornerCrank\">Tyres.CornerCrank</a>.</p></html>"));
end LineSpringDamper;
