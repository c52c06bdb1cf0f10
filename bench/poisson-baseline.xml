<!-- The Poisson baseline runs MueLu's own smoothed-aggregation defaults, not the lattice's
     tuned ones (drop tolerance, unfiltered and partly unsmoothed prolongators, Chebyshev
     degree 3), which are meant for stiff particles in a soft matrix and slow a plain
     Laplacian down: otherwise the per-DOF ratio would be measured against a weaker baseline.
     The coarse level too is MueLu's default (KLU2 on at most 2000 rows): the lattice's larger
     one (lattice/trilinos_solve.cpp, coarse_max_rows) made the Laplacian slower, 5.6 against
     4.6 s at 2.56M unknowns (medians of three alternating runs, 15 against 16 iterations). -->
<ParameterList name="forcechain">
  <ParameterList name="MueLu">
    <Parameter name="aggregation: drop tol" type="double" value="0.0"/>
    <Parameter name="coarse: max size" type="int" value="2000"/>
    <Parameter name="aggregation: preserve Dirichlet points" type="bool" value="false"/>
    <Parameter name="sa: use filtered matrix" type="bool" value="true"/>
    <ParameterList name="smoother: params">
      <Parameter name="chebyshev: degree" type="int" value="2"/>
    </ParameterList>
    <ParameterList name="level 1"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 2"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 3"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 4"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 5"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 6"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 7"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 8"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
    <ParameterList name="level 9"><Parameter name="sa: damping factor" type="double" value="1.33333333"/></ParameterList>
  </ParameterList>
</ParameterList>
