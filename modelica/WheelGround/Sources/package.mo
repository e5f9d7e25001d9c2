within WheelGround;
package Sources "Drive torques"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Torques between two frames (a motor between a cart and its wheel) as functions of time, and <a href=\"modelica://WheelGround.Sources.RollingWheelTorque\">RollingWheelTorque</a>, what a torque on a rigid wheel rolling on the ground does to the vehicle.</p></html>"));
end Sources;
