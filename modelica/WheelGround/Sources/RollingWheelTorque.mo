within WheelGround.Sources;
model RollingWheelTorque "Drive torque on a rigid wheel rolling without slip on horizontal ground: what it does to the vehicle"
  import SI = WheelGround.Units.SI;
  parameter SI.Length R "rolling radius of the wheel";
  WheelGround.Interfaces.Frame_a frame_a "vehicle body at the wheel centre (its angle is the body's)"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  WheelGround.Interfaces.RealInput tau(final quantity = "Torque", final unit = "N.m") "drive torque on the wheel against the body (positive drives towards +x)"
    annotation (Placement(transformation(extent = {{-20, -20}, {20, 20}}, rotation = 90, origin = {0, -120})));
  SI.Velocity v "velocity of the wheel centre along the ground (world x)";
  SI.AngularVelocity w "angular velocity of the body";
  SI.Power power "power of the drive: tau (v / R + w)";
equation
  v = der(frame_a.x);
  w = der(frame_a.phi);
  // the wheel is massless: the ground's tangential force balances the drive torque (tau / R, forward),
  // and the torque's reaction (+tau) acts on the body
  frame_a.fx = -tau / R;
  frame_a.fy = 0;
  frame_a.t = -tau;
  power = tau * (v / R + w);
  annotation (
    defaultComponentName = "drive",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Rectangle(extent = {{-90, -70}, {90, -90}}, lineColor = {0, 0, 0}, fillColor = {175, 175, 175},
        fillPattern = FillPattern.Backward),
      Line(points = {{-80, 0}, {0, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Ellipse(extent = {{-50, 50}, {50, -50}}, lineColor = {0, 0, 0}, fillColor = {128, 128, 128},
        fillPattern = FillPattern.Solid),
      Line(points = {{-30, 62}, {0, 70}, {30, 62}}, color = {0, 0, 127}, thickness = 0.5, arrow = {Arrow.None, Arrow.Filled}, smooth = Smooth.Bezier),
      Line(points = {{-50, -60}, {50, -60}}, color = {0, 0, 0}, arrow = {Arrow.None, Arrow.Filled}),
      Text(extent = {{-150, 80}, {150, 110}}, textString = "%name", textColor = {0, 0, 255})}),
    Documentation(info = "<html>
<p>A driven wheel whose contact with a horizontal ground does not slip and whose own mass and spin
inertia are neglected (the other axle of the step-climbing cart). A drive torque
<code>tau</code> between the body and the wheel then needs the ground's tangential force
<code>tau / R</code> to keep the wheel's spin in balance; that force pushes the wheel centre, and so
the body, forwards, while the torque's reaction <code>tau</code> (counter-clockwise) acts on the
body. The component applies both to the body frame at the wheel centre; the vertical support of
the wheel is a separate element (for example a prismatic joint along the ground). Its power is
<code>tau (v / R + w)</code>: the wheel turns with <code>v / R</code> against the ground and with
the body's rate <code>w</code> against the body.</p>
</html>"));
end RollingWheelTorque;
