within WheelGround.Vehicles;
model Forklift "Tricycle forklift on a horizontal floor, slipping tyres, load transfer (top view)"
  import SI = WheelGround.Units.SI;
  // defaults: examples/robots/tricycle_forklift.toml (unladen 1.5 t electric counterbalance truck)
  parameter SI.Mass M = 2800 "mass";
  parameter SI.MomentOfInertia I_T = 1800 "yaw inertia about the centre of mass";
  parameter SI.Length l12 = 0.45 "half the distance between the drive wheels";
  parameter SI.Length l3 = 1.25 "steer wheel behind the drive axle";
  parameter SI.Length l_MC = 0.70 "centre of mass behind the drive axle";
  parameter SI.Length h_MC = 0.55 "height of the centre of mass";
  parameter SI.Length r = 0.23 "nominal drive wheel radius";
  parameter SI.Length r3 = 0.19 "steer wheel radius";
  parameter Real mismatch(unit = "1") = 0.002 "right drive radius larger, left smaller by this fraction";
  parameter SI.TranslationalSpringConstant k_radial = 2.4e6 "stiffness of the effective rolling radius r = r0 - F_N/k (a third of the radial deflection of a ~8e5 N/m tyre)";
  parameter SI.MomentOfInertia J_drive = 4 "drive wheel and motor inertia";
  parameter SI.Time load_lag = 0.05 "lag of the load transfer behind the acceleration";
  parameter SI.Acceleration g = 9.81 "gravitational acceleration";
  parameter Integer law = 1 "traction law of all tyres: 1 linear, 2 magic formula";
  parameter Real c_x(unit = "s/m") = 4 "linear law, lateral";
  parameter Real c_y(unit = "s/m") = 5 "linear law, longitudinal";
  parameter SI.Time steer_tau = 0.1 "steering servo time constant";
  parameter SI.AngularVelocity steer_rate = 1.5 "steering servo rate limit";
  parameter Real kp(unit = "N.m.s/rad") = 150 "drive speed controllers: proportional gain";
  parameter Real ki(unit = "N.m/rad") = 600 "drive speed controllers: integral gain";
  parameter SI.Torque tau_max = 1200 "drive torque limit";
  input SI.Angle beta_cmd "steering command";
  input SI.AngularVelocity phi1_ref "right drive wheel rate target (negative drives forward)";
  input SI.AngularVelocity phi2_ref "left drive wheel rate target";

  WheelGround.Parts.Body body(m = M, I = I_T, g = 0, stateSelect = StateSelect.prefer) "the truck, frame at its centre of mass";
  WheelGround.Parts.FixedTranslation toAxle(r = {0, l_MC}) "centre of mass to the middle of the drive axle (frame R)";
  WheelGround.Parts.FixedTranslation toRight(r = {l12, 0}) "R to the right drive wheel";
  WheelGround.Parts.FixedTranslation toLeft(r = {-l12, 0}) "R to the left drive wheel";
  WheelGround.Parts.FixedTranslation toSteer(r = {0, -l3}) "R to the steer wheel";
  WheelGround.Tyres.SlipWheel right(r0 = r * (1 + mismatch), k_radial = k_radial, J = J_drive, law = law, c_x = c_x, c_y = c_y) "wheel 1";
  WheelGround.Tyres.SlipWheel left(r0 = r * (1 - mismatch), k_radial = k_radial, J = J_drive, law = law, c_x = c_x, c_y = c_y) "wheel 2";
  WheelGround.Tyres.SlipWheel steer(r0 = r3, freeRolling = true, law = law, c_x = c_x, c_y = c_y) "wheel 3";
  SI.Angle beta3(start = 0, fixed = true) "steering angle";
  SI.Acceleration a_f[2](each start = 0, each fixed = true) "lagged acceleration of the centre of mass in the body frame";
  SI.Acceleration a[2] "acceleration of the centre of mass in the body frame";
  SI.Force F_N[3] "normal loads";
  SI.Torque tau[2] "drive torques";
  Real e_int[2](each start = 0, each fixed = true, each unit = "rad") "integrated rate errors";
  SI.Velocity v_R[2] "velocity of frame R (mid drive axle) in the body frame";
  SI.AngularVelocity omega "yaw rate";
equation
  connect(body.frame_a, toAxle.frame_a);
  connect(toAxle.frame_b, toRight.frame_a);
  connect(toAxle.frame_b, toLeft.frame_a);
  connect(toAxle.frame_b, toSteer.frame_a);
  connect(toRight.frame_b, right.frame_a);
  connect(toLeft.frame_b, left.frame_a);
  connect(toSteer.frame_b, steer.frame_a);
  right.beta = 0;
  left.beta = 0;
  steer.beta = beta3;
  der(beta3) = min(max((beta_cmd - beta3) / steer_tau, -steer_rate), steer_rate);
  // load transfer of the whole vehicle (moments about the ground-level axes), lagged
  a = {cos(body.phi) * body.ax + sin(body.phi) * body.ay, -sin(body.phi) * body.ax + cos(body.phi) * body.ay};
  der(a_f) = (a - a_f) / load_lag;
  F_N[3] = (l_MC * M * g + h_MC * M * a_f[2]) / l3;
  F_N[1] = ((M * g - F_N[3]) - h_MC * M * a_f[1] / l12) / 2;
  F_N[2] = ((M * g - F_N[3]) + h_MC * M * a_f[1] / l12) / 2;
  right.F_N = F_N[1];
  left.F_N = F_N[2];
  steer.F_N = F_N[3];
  // speed controllers (continuous PI with a torque limit)
  der(e_int) = {phi1_ref - right.phi_dot, phi2_ref - left.phi_dot};
  tau = {min(max(kp * (phi1_ref - right.phi_dot) + ki * e_int[1], -tau_max), tau_max),
         min(max(kp * (phi2_ref - left.phi_dot) + ki * e_int[2], -tau_max), tau_max)};
  right.tau = tau[1];
  left.tau = tau[2];
  steer.tau = 0;
  omega = body.w;
  v_R = {cos(body.phi) * der(toAxle.frame_b.x) + sin(body.phi) * der(toAxle.frame_b.y),
         -sin(body.phi) * der(toAxle.frame_b.x) + cos(body.phi) * der(toAxle.frame_b.y)};
  annotation (Documentation(info = "<html>
<p>The tricycle forklift of Gracia &amp; Tornero (2007), Fig. 4, as the slip plant of
<code>pysim.wmr.forklift</code>: a rigid body in the floor plane on two driven
<a href=\"modelica://WheelGround.Tyres.SlipWheel\">SlipWheels</a> at (+-l12, 0) and a free-rolling
steered one at (0, -l3) (frame R mid drive axle, y forward), normal loads from the whole vehicle's
moment balance with the centre of mass at height h_MC (the drive torques are internal and do not
enter it), lagged by load_lag; load-dependent rolling radii and a left/right radius mismatch; a
steering servo and PI speed control of the drive wheels. The inputs are the steering command and
the two wheel-rate targets.</p>
</html>"));
end Forklift;
