within WheelGround.Vehicles;
model StepClimbingCartRamp "Step-climbing cart driven by a capped torque ramp"
  extends PartialStepClimbingCart;
  parameter WheelGround.Units.SI.Torque T_max = 4.6 "cap of the ramp";
  parameter WheelGround.Units.SI.TorqueRate rate = 0.5 "rate of rise (Sec. IV.B)";
  WheelGround.Sources.TorqueRamp motor(T0 = T0, T_max = T_max, rate = rate, t_on = t_on) "motor between wheel and cart"
    annotation (Placement(transformation(extent = {{-90, 70}, {-70, 90}})));
equation
  connect(tyre.frame_b, motor.frame_a)
    annotation (Line(points = {{-130, 40}, {-120, 40}, {-120, 80}, {-100, 80}, {-90, 80}}, color = {95, 95, 95}, thickness = 0.5));
  connect(axle.frame_b, motor.frame_b)
    annotation (Line(points = {{-70, 40}, {-60, 40}, {-60, 80}, {-70, 80}}, color = {95, 95, 95}, thickness = 0.5));
  T = motor.tau;
  annotation (
    Icon(coordinateSystem(preserveAspectRatio = true, extent = {{-100, -100}, {100, 100}}), graphics = {
      Text(extent = {{-60, 20}, {0, 0}}, textString = "ramp", textColor = {0, 0, 127})}),
    Documentation(info = "<html><p>The cart of <a href=\"modelica://WheelGround.Vehicles.PartialStepClimbingCart\">PartialStepClimbingCart</a> with the torque rising from <code>T0</code> at <code>rate</code> from <code>t_on</code> until it reaches <code>T_max</code>.</p></html>"));
end StepClimbingCartRamp;
