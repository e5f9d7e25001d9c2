within WheelGround.Types;
type TractionLaw = enumeration(
    linear "F = -F_N diag(c_x, c_y) v_slip (Gracia and Tornero 2007, eq. 63)",
    magicFormula "magic-formula curves of slip angle and slip ratio (Gracia and Tornero 2007, eq. 39)")
  "Friction law between a tyre and the floor"
  annotation (Documentation(info = "<html><p>The traction law of <a href=\"modelica://WheelGround.Tyres.SlipWheel\">Tyres.SlipWheel</a>.</p></html>"));
