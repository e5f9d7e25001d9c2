within WheelGround;
package Examples "Examples that double as regression cases"
  annotation (Documentation(info = "<html>
<p>Every example has an <code>experiment</code> annotation and a reference trajectory
<code>&lt;Example&gt;_ref.csv</code> beside it, written by <code>python -m pysim modelica
references</code> from a rumoca simulation and compared in the test suite.</p>
<ul>
<li><a href=\"modelica://WheelGround.Examples.Pendulum\">Pendulum</a> and
<a href=\"modelica://WheelGround.Examples.SliderCrank\">SliderCrank</a> check the components
against closed-form answers (period of a large-amplitude pendulum; slider-crank kinematics and
energy conservation);</li>
<li>the StepClimbing examples are the cart of Wilhelm et al. (2007) at the published step
heights.</li>
</ul>
</html>"));
end Examples;
