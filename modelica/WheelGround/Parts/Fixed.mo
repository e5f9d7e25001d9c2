within WheelGround.Parts;
model Fixed "Frame fixed in the world"
  parameter WheelGround.Units.SI.Position r[2] = {0, 0} "position of the frame in the world frame";
  parameter WheelGround.Units.SI.Angle phi = 0 "angle of the frame";
  WheelGround.Interfaces.Frame_b frame "the fixed frame";
equation
  frame.x = r[1];
  frame.y = r[2];
  frame.phi = phi;
  annotation (Documentation(info = "<html><p>A frame at a fixed position and angle in the world (ground, step corner, guide rail).</p></html>"));
end Fixed;
