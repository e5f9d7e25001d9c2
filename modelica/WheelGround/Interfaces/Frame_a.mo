within WheelGround.Interfaces;
connector Frame_a "First frame of a component (filled icon)"
  extends Frame;
  annotation (Documentation(info = "<html><p>Identical to <a href=\"modelica://WheelGround.Interfaces.Frame\">Frame</a>; the name marks the first side of a two-frame component.</p></html>"));
end Frame_a;
