within WheelGround;
package Forces "Force elements"
  annotation (Documentation(info = "<html><p>Compliant elements acting between two frames.</p></html>"));
end Forces;
