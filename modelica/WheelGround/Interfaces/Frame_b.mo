within WheelGround.Interfaces;
connector Frame_b "Second frame of a component (open icon)"
  extends Frame;
  annotation (Documentation(info = "<html><p>Identical to <a href=\"modelica://WheelGround.Interfaces.Frame\">Frame</a>; the name marks the second side of a two-frame component.</p></html>"));
end Frame_b;
