within WheelGround;
package Units "Units and types"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html>
<p>Type definitions. The Modelica Standard Library is not required: <a href=\"modelica://WheelGround.Units.SI\">SI</a>
repeats the few types of <code>Modelica.Units.SI</code> this library uses, with the same names,
quantities and units, so that models read like standard Modelica.</p>
</html>"));
end Units;
