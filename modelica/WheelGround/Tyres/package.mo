within WheelGround;
package Tyres "Elastic tyre elements for step climbing and slipping wheels on a floor"
  extends WheelGround.Icons.Package;
  annotation (Documentation(info = "<html>
<p>The elastic-tyre model of Wilhelm et al. (2007): while the wheel rolls over a step corner the
tyre is a radial spring-damper between the corner and the wheel centre
(<a href=\"modelica://WheelGround.Tyres.CornerCrank\">CornerCrank</a>), and while it still presses
on the lower ground a vertical spring-damper acts between the tyre and the ground
(<a href=\"modelica://WheelGround.Tyres.GroundContact\">GroundContact</a>). Both are massless. <a href=\"modelica://WheelGround.Tyres.FrictionCorner\">FrictionCorner</a> is the corner contact of a free wheel: unilateral, with Coulomb friction and a stick/slip switch. <a href=\"modelica://WheelGround.Tyres.SlipWheel\">SlipWheel</a> is a wheel with slip on a horizontal floor (top view) after Gracia and Tornero (2007).</p>
</html>"));
end Tyres;
