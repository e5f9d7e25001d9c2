within WheelGround.Tyres;
model SlipWheel "Wheel on a horizontal floor (top view) with slip and a traction law"
  import SI = WheelGround.Units.SI;
  parameter SI.Length r0 "unloaded rolling radius";
  parameter SI.TranslationalSpringConstant k_radial = 1e15 "radial tyre stiffness: rolling radius r0 - F_N / k_radial";
  parameter SI.MomentOfInertia J = 1 "spin inertia of the wheel (with what turns with it)";
  parameter Boolean freeRolling = false "true: a light, undriven wheel: no longitudinal force, no spin state"
    annotation (Evaluate = true);
  parameter WheelGround.Types.TractionLaw law = WheelGround.Types.TractionLaw.linear "traction law: linear (eq. 63) or magic formula on slip angle and ratio (eq. 39)"
    annotation (Evaluate = true);
  parameter Real c_x(unit = "s/m") = 4 "linear law: lateral force per unit load and sliding speed";
  parameter Real c_y(unit = "s/m") = 5 "linear law: longitudinal force per unit load and sliding speed";
  parameter Real Bx(unit = "1") = 8 "magic formula, lateral: B";
  parameter Real Cx(unit = "1") = 1.3 "magic formula, lateral: C";
  parameter Real Dx(unit = "1") = 0.8 "magic formula, lateral: D (peak friction coefficient)";
  parameter Real Ex(unit = "1") = -0.5 "magic formula, lateral: E";
  parameter Real By(unit = "1") = 10 "magic formula, longitudinal: B";
  parameter Real Cy(unit = "1") = 1.65 "magic formula, longitudinal: C";
  parameter Real Dy(unit = "1") = 0.85 "magic formula, longitudinal: D (peak friction coefficient)";
  parameter Real Ey(unit = "1") = 0 "magic formula, longitudinal: E";
  parameter SI.Velocity v_min = 0.3 "floor of the reference speed in the slip angle and ratio";
  WheelGround.Interfaces.Frame_a frame_a "mounting frame on the vehicle body (wheel centre, body orientation)"
    annotation (Placement(transformation(extent = {{-120, -20}, {-80, 20}})));
  WheelGround.Interfaces.RealInput beta(final quantity = "Angle", final unit = "rad") "angle from the mounting frame's x axis to the wheel axle (steering)"
    annotation (Placement(transformation(extent = {{-20, -20}, {20, 20}}, rotation = 90, origin = {-60, -120})));
  WheelGround.Interfaces.RealInput F_N(final quantity = "Force", final unit = "N") "normal load"
    annotation (Placement(transformation(extent = {{-20, -20}, {20, 20}}, rotation = 90, origin = {0, -120})));
  WheelGround.Interfaces.RealInput tau(final quantity = "Torque", final unit = "N.m") "drive torque on the wheel (not used if freeRolling)"
    annotation (Placement(transformation(extent = {{-20, -20}, {20, 20}}, rotation = 90, origin = {60, -120})));
  SI.AngularVelocity phi_dot(start = 0) "spin rate; positive moves the contact point along the wheel's +y";
  SI.Angle phi(start = 0) "spin angle";
  SI.Length r "loaded rolling radius";
  SI.Velocity v_point[2] "velocity of the body point at the wheel, in the wheel frame (x: axle, y: rolling)";
  SI.Velocity v_slip[2] "sliding velocity of the contact point, in the wheel frame (eqs. 1-3)";
  SI.Force F[2] "friction force of the floor on the wheel, in the wheel frame";
  Real alpha_s(unit = "rad") "slip angle (eq. 39)";
  Real s(unit = "1") "slip ratio (eq. 39)";
  SI.Velocity vx0 "world x velocity of the wheel centre";
  SI.Velocity vy0 "world y velocity of the wheel centre";
  SI.Angle psi "angle of the wheel axle in the world frame";
equation
  vx0 = der(frame_a.x);
  vy0 = der(frame_a.y);
  psi = frame_a.phi + beta;
  v_point = {cos(psi) * vx0 + sin(psi) * vy0, -sin(psi) * vx0 + cos(psi) * vy0};
  r = r0 - F_N / k_radial;
  if freeRolling then
    phi_dot = -v_point[2] / r;
  else
    J * der(phi_dot) = tau + r * F[2];
  end if;
  der(phi) = phi_dot;
  v_slip = {v_point[1], v_point[2] + r * phi_dot};
  alpha_s = atan(v_slip[1] / max(abs(v_point[2]), v_min));
  s = v_slip[2] / max(max(abs(r * phi_dot), abs(v_point[2])), v_min);
  if law == WheelGround.Types.TractionLaw.linear then
    F[1] = -F_N * c_x * v_slip[1];
    F[2] = if freeRolling then 0 else -F_N * c_y * v_slip[2];
  else
    F[1] = -F_N * Dx * sin(Cx * atan(Bx * alpha_s - Ex * (Bx * alpha_s - atan(Bx * alpha_s))));
    F[2] = if freeRolling then 0 else -F_N * Dy * sin(Cy * atan(By * s - Ey * (By * s - atan(By * s))));
  end if;
  // the floor's force acts on the vehicle through the mounting frame (cut force = its negative)
  frame_a.fx = -(cos(psi) * F[1] - sin(psi) * F[2]);
  frame_a.fy = -(sin(psi) * F[1] + cos(psi) * F[2]);
  frame_a.t = 0;
  annotation (
    defaultComponentName = "wheel",
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Line(points = {{-80, 0}, {-30, 0}}, color = {95, 95, 95}, thickness = 0.5),
      Rectangle(extent = {{-30, 80}, {30, -80}}, lineColor = {0, 0, 0}, fillColor = {64, 64, 64},
        fillPattern = FillPattern.Solid, radius = 15),
      Line(points = {{-30, 60}, {30, 60}}, color = {160, 160, 160}), Line(points = {{-30, 30}, {30, 30}}, color = {160, 160, 160}),
      Line(points = {{-30, 0}, {30, 0}}, color = {160, 160, 160}), Line(points = {{-30, -30}, {30, -30}}, color = {160, 160, 160}),
      Line(points = {{-30, -60}, {30, -60}}, color = {160, 160, 160}),
      Line(points = {{50, -50}, {50, 50}}, color = {0, 0, 0}, arrow = {Arrow.None, Arrow.Filled}),
      Text(extent = {{-150, 90}, {150, 120}}, textString = "%name", textColor = {0, 0, 255}),
      Text(extent = {{-100, -80}, {-20, -100}}, textString = "beta", textColor = {0, 0, 127}),
      Text(extent = {{-40, -80}, {40, -100}}, textString = "F_N", textColor = {0, 0, 127}),
      Text(extent = {{20, -80}, {100, -100}}, textString = "tau", textColor = {0, 0, 127})}),
    Documentation(info = "<html>
<p>A wheel seen from above, for vehicles moving on a horizontal floor (the planar frames then hold
floor coordinates and the yaw angle; gravity is out of the plane). The wheel frame turns by
<code>beta</code> from the mounting frame: x along the axle, y along the wheel plane. The sliding
velocity of the contact point is the velocity of the body point plus the rolling term
<code>r phi_dot</code> along y (Gracia &amp; Tornero 2007, eqs. 1-3 for a centred wheel); the floor's
friction follows the linear law (63) <code>F = -F_N diag(c_x, c_y) v_slip</code> or a magic-formula
curve of the slip angle and slip ratio of eq. (39). The spin obeys
<code>J phi_dot' = tau + r F_y</code> (eq. 65); a free-rolling light wheel carries no longitudinal
force and rolls with the ground. The rolling radius shrinks with the load. The steering angle, the normal load and the drive torque are signal inputs (<code>RealInput</code>); the traction law is the structural parameter <code>law</code> of type <a href=\"modelica://WheelGround.Types.TractionLaw\">Types.TractionLaw</a>.</p>
</html>"));
end SlipWheel;
