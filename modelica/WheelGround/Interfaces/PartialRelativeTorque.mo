within WheelGround.Interfaces;
partial model PartialRelativeTorque "Torque between two frames, no forces"
  extends WheelGround.Interfaces.PartialTwoFrames;
  WheelGround.Units.SI.Torque tau "torque exerted on the body at frame_b (-tau on the body at frame_a)";
  WheelGround.Units.SI.Angle phi_rel "angle of frame_b relative to frame_a";
  WheelGround.Units.SI.Power power "power delivered to the mechanism";
equation
  frame_a.fx = 0;
  frame_a.fy = 0;
  frame_b.fx = 0;
  frame_b.fy = 0;
  // cut torques act on this component: the connected bodies receive their negatives
  frame_a.t = tau;
  frame_b.t = -tau;
  phi_rel = frame_b.phi - frame_a.phi;
  power = tau * der(phi_rel);
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-80, 80}, {80, -80}}, lineColor = {0, 0, 0}, fillColor = {255, 255, 255},
        fillPattern = FillPattern.Solid, radius = 10),
      Line(points = {{-80, 0}, {-40, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{40, 0}, {80, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Line(points = {{-30, -50}, {-50, -20}, {-50, 20}, {-30, 50}, {0, 60}, {30, 50}, {50, 20}},
        color = {0, 0, 0}, thickness = 0.5, smooth = Smooth.Bezier),
      Polygon(points = {{50, 40}, {64, 10}, {36, 10}, {50, 40}}, lineColor = {0, 0, 0}, fillColor = {0, 0, 0},
        fillPattern = FillPattern.Solid)}),
    Documentation(info = "<html>
<p>An actuator between two bodies (for example a motor between cart and wheel): it exerts the
torque <code>tau</code> on the body connected at <code>frame_b</code> and <code>-tau</code> on the
body at <code>frame_a</code>, and no force. Its power is <code>tau der(phi_b - phi_a)</code>.
Extending classes give the equation for <code>tau</code>.</p>
</html>"));
end PartialRelativeTorque;
