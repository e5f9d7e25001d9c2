within WheelGround;
package Icons "Icons of the library's packages and examples (as Modelica.Icons)"
  extends WheelGround.Icons.IconsPackage;
  annotation (Documentation(info = "<html><p>Partial classes that only carry an icon, drawn as the corresponding classes of <code>Modelica.Icons</code>: packages extend <code>Package</code>, example packages <code>ExamplesPackage</code>, runnable examples <code>Example</code>, documentation classes <code>Information</code>, <code>ReleaseNotes</code> and <code>References</code>.</p></html>"));
end Icons;
