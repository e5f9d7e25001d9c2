within WheelGround.Examples;
model ForkliftSteadyTurn "Forklift turning at constant steering and wheel-rate targets until steady"
  extends WheelGround.Vehicles.Forklift(beta_cmd = 0.35, phi1_ref = -(speed + l12 * omega_kin) / r,
    phi2_ref = -(speed - l12 * omega_kin) / r, body(phi(start = 0, fixed = true), x(start = 0, fixed = true),
    y(start = 0, fixed = true), vx(start = 0, fixed = true), vy(start = 0, fixed = true), w(start = 0, fixed = true)),
    beta3(start = 0.35), right(phi_dot(start = 0, fixed = true), phi(fixed = true)),
    left(phi_dot(start = 0, fixed = true), phi(fixed = true)), steer(phi(fixed = true)));
  extends WheelGround.Icons.Example;
  parameter WheelGround.Units.SI.Velocity speed = 2 "target speed of R";
  final parameter WheelGround.Units.SI.AngularVelocity omega_kin = -tan(0.35) * speed / l3 "no-slip yaw rate";
  annotation (
    experiment(StartTime = 0, StopTime = 40, Interval = 0.01, Tolerance = 1e-8),
    Documentation(info = "<html><p>From rest, steering held at 0.35 rad and the drive-wheel targets of
a 2 m/s no-slip turn: the truck accelerates and settles into a uniform turn whose body velocity is
the quasi-static slip model with the centripetal term (eq. 66); the test suite compares the steady
state with the CasADi plant of <code>pysim.wmr.forklift</code>.</p></html>"));
end ForkliftSteadyTurn;
