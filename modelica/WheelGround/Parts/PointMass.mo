within WheelGround.Parts;
model PointMass "Point mass in uniform gravity: no rotational inertia, transmits no torque"
  parameter WheelGround.Units.SI.Mass m(min = 0) "mass (> 0)";
  parameter WheelGround.Units.SI.Acceleration g = 9.81 "gravitational acceleration, acting along -y";
  WheelGround.Interfaces.Frame_a frame_a "frame at the mass"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  WheelGround.Units.SI.Position x "x of the mass";
  WheelGround.Units.SI.Position y "y of the mass";
  WheelGround.Units.SI.Velocity vx "velocity, x";
  WheelGround.Units.SI.Velocity vy "velocity, y";
  WheelGround.Units.SI.Acceleration ax "acceleration, x";
  WheelGround.Units.SI.Acceleration ay "acceleration, y";
  WheelGround.Units.SI.Energy E_kin "kinetic energy";
  WheelGround.Units.SI.Energy E_pot "potential energy in gravity, zero at y = 0";
equation
  assert(m > 0, "PointMass: the mass m must be > 0");
  x = frame_a.x;
  y = frame_a.y;
  vx = der(x);
  vy = der(y);
  ax = der(vx);
  ay = der(vy);
  m * ax = frame_a.fx;
  m * ay = frame_a.fy - m * g;
  frame_a.t = 0;
  E_kin = 0.5 * m * (vx ^ 2 + vy ^ 2);
  E_pot = m * g * y;
  annotation (
    defaultComponentName = "pointMass",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-80, 0}, {-40, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Ellipse(extent = {{-40, 40}, {40, -40}}, lineColor = {0, 24, 48}, fillColor = {0, 127, 255},
        fillPattern = FillPattern.Sphere),
      Text(extent = {{-150, 60}, {150, 100}}, textString = "%name", textColor = {0, 0, 255}),
      Text(extent = {{-150, -50}, {150, -80}}, textString = "m=%m", textColor = {0, 0, 0})}),
    Documentation(info = "<html><p>A mass concentrated at the frame origin (as <code>Modelica.Mechanics.MultiBody.Parts.PointMass</code>): translational Newton equations in gravity along -y, no rotational inertia, so it exerts no torque on the frame (<code>frame_a.t = 0</code>) and does not determine the frame's angle.</p></html>"));
end PointMass;
