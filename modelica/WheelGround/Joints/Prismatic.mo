within WheelGround.Joints;
model Prismatic "Ideal prismatic joint (slider)"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter Real e[2](each final unit = "1") = {1, 0} "unit vector of the sliding axis, resolved in frame_a";
  parameter StateSelect stateSelect = StateSelect.default "state selection of s and v";
  WheelGround.Units.SI.Position s(start = 0, stateSelect = stateSelect) "displacement of frame_b along the axis";
  WheelGround.Units.SI.Velocity v(start = 0, stateSelect = stateSelect) "der(s)";
  Real e0[2](each unit = "1") "sliding axis resolved in the world frame";
  WheelGround.Units.SI.Position r0[2] "vector from frame_a to frame_b in the world frame";
equation
  e0 = {cos(frame_a.phi) * e[1] - sin(frame_a.phi) * e[2], sin(frame_a.phi) * e[1] + cos(frame_a.phi) * e[2]};
  r0 = s * e0;
  frame_b.x = frame_a.x + r0[1];
  frame_b.y = frame_a.y + r0[2];
  frame_b.phi = frame_a.phi;
  v = der(s);
  frame_a.fx + frame_b.fx = 0;
  frame_a.fy + frame_b.fy = 0;
  frame_a.t + frame_b.t + r0[1] * frame_b.fy - r0[2] * frame_b.fx = 0;
  e0[1] * frame_b.fx + e0[2] * frame_b.fy = 0 "no force along the free axis";
  annotation (Documentation(info = "<html><p>frame_b slides along the axis <code>e</code> of frame_a (a unit vector) by <code>s</code> and keeps frame_a's angle. A force along the axis is a separate element connected to the same frames (for example <a href=\"modelica://WheelGround.Forces.LineSpringDamper\">Forces.LineSpringDamper</a>).</p></html>"));
end Prismatic;
