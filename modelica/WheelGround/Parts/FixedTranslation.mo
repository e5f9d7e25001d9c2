within WheelGround.Parts;
model FixedTranslation "Rigid, massless link from frame_a to frame_b"
  extends WheelGround.Interfaces.PartialTwoFrames;
  parameter WheelGround.Units.SI.Position r[2] = {1, 0} "vector from frame_a to frame_b, resolved in frame_a";
  WheelGround.Units.SI.Position r0[2] "vector from frame_a to frame_b, resolved in the world frame";
equation
  r0 = {cos(frame_a.phi) * r[1] - sin(frame_a.phi) * r[2], sin(frame_a.phi) * r[1] + cos(frame_a.phi) * r[2]};
  frame_b.x = frame_a.x + r0[1];
  frame_b.y = frame_a.y + r0[2];
  frame_b.phi = frame_a.phi;
  // massless: forces and torques balance
  frame_a.fx + frame_b.fx = 0;
  frame_a.fy + frame_b.fy = 0;
  frame_a.t + frame_b.t + r0[1] * frame_b.fy - r0[2] * frame_b.fx = 0;
  annotation (
    defaultComponentName = "fixedTranslation",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-100, 10}, {100, -10}}, lineColor = {0, 0, 0}, fillColor = {235, 235, 235},
        fillPattern = FillPattern.Solid),
      Text(extent = {{-150, -30}, {150, -60}}, textString = "r=%r", textColor = {0, 0, 0})}),
    Documentation(info = "<html><p>Places frame_b at the body-fixed offset <code>r</code> from frame_a, with the same angle. Massless, so the cut forces balance and the torque balance includes the moment of the force at frame_b about frame_a.</p></html>"));
end FixedTranslation;
