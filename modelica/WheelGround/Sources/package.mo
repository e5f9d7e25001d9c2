within WheelGround;
package Sources "Drive torques"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html><p>Torques between two frames (a motor between a cart and its wheel) as functions of time.</p></html>"));
end Sources;
