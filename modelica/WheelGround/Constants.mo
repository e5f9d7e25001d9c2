within WheelGround;
package Constants "Mathematical constants (subset of Modelica.Constants, same names)"
  extends WheelGround.Icons.Package;
  final constant Real pi = 2 * asin(1.0) "as Modelica.Constants.pi";
  annotation (Documentation(info = "<html><p>The constants the library uses, defined as in <code>Modelica.Constants</code> so that a user with the Modelica Standard Library can substitute it.</p></html>"));
end Constants;
